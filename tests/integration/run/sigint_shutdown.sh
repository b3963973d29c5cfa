#!/bin/bash
# SIGINT ends hesa run cleanly: exit 0, the loop winds down (assist released, torque commands
# ramp to zero) and disables the drives; the recording is complete (flushed) and its last row
# commands zero torque on both legs.
set -euo pipefail
: "${HESA:?}" "${HESA_SOURCE_DIR:?}"
cd "$HESA_SOURCE_DIR"
tmp=$(mktemp -d)
run=""
trap '[ -n "$run" ] && kill -9 $run 2>/dev/null; rm -rf "$tmp"' EXIT
"$HESA" run --config config/hesa.yaml --duration 120 --domain 156 --record "$tmp/rec" >"$tmp/run.out" 2>&1 &
run=$!
for _ in $(seq 1 300); do  # bounded poll (30 s): the recording has 2000+ ticks (past standby)
  [ -f "$tmp/rec/ticks.csv" ] && [ "$(wc -l <"$tmp/rec/ticks.csv")" -gt 2200 ] && break
  sleep 0.1
done
kill -INT $run
rc=0
wait $run || rc=$?
run=""
cat "$tmp/run.out"
[ $rc -eq 0 ] || { echo "FAIL: exit $rc"; exit 1; }
grep -q "drives disabled" "$tmp/run.out" || { echo "FAIL: no clean shutdown"; exit 1; }
ticks=$(sed -n 's/^hesa run: ticks \([0-9]*\),.*/\1/p' "$tmp/run.out")
[ "$ticks" -lt 60000 ] || { echo "FAIL: SIGINT did not stop the run ($ticks ticks)"; exit 1; }
recorded=$(grep -v '^#' "$tmp/rec/replay_out.csv" | tail -n +2 | wc -l)
echo "ticks $ticks, recorded rows $recorded"
[ "$recorded" -eq "$ticks" ] || { echo "FAIL: recording incomplete"; exit 1; }
last=$(tail -1 "$tmp/rec/replay_out.csv" | cut -d, -f10,17)
echo "last row torque commands (left,right): $last"
echo "$last" | awk -F, '{ exit !($1 == 0 && $2 == 0) }' || { echo "FAIL: torque not zero at the end"; exit 1; }
echo PASS
