#!/bin/bash
# S32/S33: `hesa run --record` killed with SIGKILL (no clean end): the recording's torn tails
# are read up to the cut, and `hesa replay --ticks` reproduces the run exactly up to where the
# raw log ends, saying so (it used to refuse the pair as "not from the same run").
set -euo pipefail
: "${HESA:?}" "${HESA_SOURCE_DIR:?}"
cd "$HESA_SOURCE_DIR"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$HESA" run --config config/hesa.yaml --duration 60 --domain 175 --record "$tmp/rec" \
  --no-realtime --quiet >"$tmp/run.out" 2>&1 &
pid=$!
sleep 8
kill -9 "$pid"
wait "$pid" 2>/dev/null || true
"$HESA" replay --config config/hesa.yaml --input "$tmp/rec/raw.csv" --ticks "$tmp/rec/ticks.csv" \
  --output "$tmp/replay.csv" --quiet >"$tmp/replay.out" 2>&1 || { cat "$tmp/replay.out"; echo "FAIL: refused"; exit 1; }
cat "$tmp/replay.out"
grep -q "the raw log ends first (the run did not end cleanly); replayed exactly up to the tick before\|the last line is torn" "$tmp/replay.out" \
  || { echo "FAIL: the cut is not reported"; exit 1; }
n=$(($(wc -l <"$tmp/replay.csv") - 1))
[ "$n" -gt 1000 ] || { echo "FAIL: only $n rows replayed"; exit 1; }
head -n "$n" "$tmp/rec/replay_out.csv" >"$tmp/recorded.head"
head -n "$n" "$tmp/replay.csv" >"$tmp/replayed.head"
cmp "$tmp/recorded.head" "$tmp/replayed.head" || { echo "FAIL: replay differs from the run"; exit 1; }
echo "PASS: $n ticks replay exactly"
