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
# This shared VM stalls a tick by up to ~100 ms now and then: S11 and S12's stream timeout are
# loosened (engineering override, S37), or the latched faults would refuse the resets.
sed -e 's|overrun_consecutive_limit: 2 |overrun_consecutive_limit: 10 |' \
    -e 's|overrun_share_limit: 0.001 |overrun_share_limit: 0.1 |' \
    -e 's|^  stream_timeout_s: 0.02 |  stream_timeout_s: 0.2 |' \
    -e 's|^  rejected_frames_limit_per_s: 10 .*|&\n  engineering_override: "latency bench on a shared VM"|' \
    config/hesa.yaml >"$tmp/hesa.yaml"
"$hesa" run --config "$tmp/hesa.yaml" --operator station --duration 120 --domain 176 \
  >"$tmp/run.out" 2>"$tmp/run.err" &
run=$!
"$hesa" op --domain 176 --id bench --wait 20 bench --count "$pairs"
kill -INT $run
wait $run || true
grep -E "wake-up latency|overruns|acknowledged" "$tmp/run.out"
