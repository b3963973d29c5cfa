#!/bin/bash
# `hesa run` with simulated devices: when the process is held up (SIGSTOP for 0.5 s, as a
# loaded machine would), the simulated wearer cannot catch up all the missed periods in one
# tick and falls behind the clock; the run's summary says at how many ticks.
set -euo pipefail
: "${HESA:?}" "${HESA_SOURCE_DIR:?}"
cd "$HESA_SOURCE_DIR"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$HESA" run --config config/hesa.yaml --duration 4 --no-realtime --domain 159 --quiet \
  >"$tmp/run.out" 2>&1 &
pid=$!
sleep 2
kill -STOP "$pid"
sleep 0.5
kill -CONT "$pid"
wait "$pid" || { cat "$tmp/run.out"; echo "FAIL: hesa run failed"; exit 1; }
cat "$tmp/run.out"
grep -q "^hesa run: the simulated wearer fell behind the clock at [1-9][0-9]* ticks" "$tmp/run.out" ||
  { echo "FAIL: the lagging ticks are not reported"; exit 1; }
echo PASS
