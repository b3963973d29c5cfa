#!/bin/bash
# Command-to-effect latency of the operator station: `hesa run --operator station` (simulated
# wearer, 500 Hz, SCHED_FIFO when permitted) and `hesa op bench` in another process on loopback
# (SHM + 127.0.0.1, inside `unshare -n`): e-stop/reset pairs, each from the command's write to
# the control tick that took it (the tick's wake-up time, CLOCK_MONOTONIC in both processes).
# Usage: command_latency.sh BUILD_DIR [PAIRS]   (run from the source folder; prints, asserts nothing)
set -euo pipefail
build=${1:?build dir}
pairs=${2:-500}
if [ -z "${HESA_IN_NETNS:-}" ]; then
  exec unshare -n env HESA_IN_NETNS=1 bash "$0" "$@"
fi
ip link set lo up
hesa=$build/apps/hesa
tmp=$(mktemp -d)
trap 'kill $run 2>/dev/null || true; rm -rf "$tmp"' EXIT
"$hesa" run --config config/hesa.yaml --operator station --duration 120 --domain 176 \
  >"$tmp/run.out" 2>"$tmp/run.err" &
run=$!
"$hesa" op --domain 176 --id bench --wait 20 bench --count "$pairs"
kill -INT $run
wait $run || true
grep -E "wake-up latency|overruns|acknowledged" "$tmp/run.out"
