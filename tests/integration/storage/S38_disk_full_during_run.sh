#!/bin/bash
# S38: the recording disk fills up during `hesa run` (simulated hardware, assisting): no crash,
# the recording stops with a message naming the file, the tick and the system's reason, the
# storage event goes out, assistance ramps out, the drives are disabled and the run ends with
# exit code 1. S32: the cut recording replays exactly up to the cut.
set -euo pipefail
: "${HESA:?}" "${HESA_SOURCE_DIR:?}"
cd "$HESA_SOURCE_DIR"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/full_disk.sh"
mount_small_disk 2m
set +e
"$HESA" run --config config/hesa.yaml --duration 60 --domain 173 --record "$tmp/full/rec" \
  --no-realtime >"$tmp/run.out" 2>&1
code=$?
set -e
cat "$tmp/run.out"
[ "$code" -eq 1 ] || { echo "FAIL: exit code $code, expected 1"; exit 1; }
grep -q "terminate called\|Aborted" "$tmp/run.out" && { echo "FAIL: crashed"; exit 1; }
grep -q "the recording stopped: $tmp/full/rec/[a-z_]*\.csv: write failed .* at tick [0-9]*: No space left on device; assistance ramps out" "$tmp/run.out" \
  || { echo "FAIL: no message naming the file, tick and reason"; exit 1; }
stopped=$(grep -c "the recording stopped" "$tmp/run.out")
[ "$stopped" -eq 1 ] || { echo "FAIL: the storage fault is said $stopped times, expected once"; exit 1; }
grep -q "final mode .*, drives disabled" "$tmp/run.out" || { echo "FAIL: drives not disabled"; exit 1; }
ticks=$(sed -n 's/^hesa run: ticks \([0-9]*\),.*/\1/p' "$tmp/run.out")
[ "$ticks" -lt 25000 ] || { echo "FAIL: the run did not end early ($ticks ticks)"; exit 1; }
# The cut recording replays; up to the cut it reproduces the run exactly.
cp -r "$tmp/full/rec" "$tmp/rec"
"$HESA" replay --config config/hesa.yaml --input "$tmp/rec/raw.csv" --ticks "$tmp/rec/ticks.csv" \
  --output "$tmp/replay.csv" --quiet >"$tmp/replay.out" 2>&1 || { cat "$tmp/replay.out"; echo "FAIL: replay refused"; exit 1; }
cat "$tmp/replay.out"
replay_matches_recording
echo "PASS: recording stopped after $ticks ticks; $n ticks replay exactly"
