#!/bin/bash
# S32/S33: `hesa run --record` killed with SIGKILL (no clean end): the recording's torn tails
# are read up to the cut, and `hesa replay --ticks` reproduces the run exactly up to where the
# raw log ends, saying so (it used to refuse the pair as "not from the same run").
set -euo pipefail
: "${HESA:?}" "${HESA_SOURCE_DIR:?}"
cd "$HESA_SOURCE_DIR"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/full_disk.sh"
"$HESA" run --config config/hesa.yaml --duration 60 --domain 175 --record "$tmp/rec" \
  --no-realtime --quiet >"$tmp/run.out" 2>&1 &
pid=$!
sleep 8
kill -9 "$pid"
wait "$pid" 2>/dev/null || true
"$HESA" replay --config config/hesa.yaml --input "$tmp/rec/raw.csv" --ticks "$tmp/rec/ticks.csv" \
  --output "$tmp/replay.csv" --quiet >"$tmp/replay.out" 2>&1 || { cat "$tmp/replay.out"; echo "FAIL: refused"; exit 1; }
cat "$tmp/replay.out"
# Killed between two flushes, the files may also end on whole lines with the tick log behind
# the raw log: then the replay simply ends with the tick log. Either way it must be exact.
grep "the raw log ends first\|the last line is torn" "$tmp/replay.out" || echo "(the tick log ends first: no cut to report)"
replay_matches_recording
echo "PASS: $n ticks replay exactly"
