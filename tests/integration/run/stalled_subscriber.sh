#!/bin/bash
# S17: a subscriber process that stops taking (SIGSTOP) must not block the control thread. Two
# runs of 8 s on domain 153: one with a live monitor, one with the monitor stopped. Their loop
# statistics are printed (not asserted: shared VM). Asserted: the stalled run completes its ticks
# (ticks + missed periods = 8 s of periods + the wind-down, within bounds) and exits cleanly.
set -euo pipefail
: "${HESA:?}" "${HESA_SOURCE_DIR:?}"
cd "$HESA_SOURCE_DIR"
tmp=$(mktemp -d)
mon=""
trap '[ -n "$mon" ] && { kill -CONT $mon; kill $mon; } 2>/dev/null; rm -rf "$tmp"' EXIT
check() {  # $1: output file
  local ticks missed
  ticks=$(sed -n 's/^hesa run: ticks \([0-9]*\),.*/\1/p' "$1")
  missed=$(sed -n 's/.*missed periods \([0-9]*\),.*/\1/p' "$1")
  local total=$((ticks + missed))
  echo "ticks $ticks + missed $missed = $total (expected 4000 .. 4655: 8 s at 500 Hz + wind-down <= 1.3 s)"
  [ "$total" -ge 4000 ] && [ "$total" -le 4655 ] || { echo "FAIL: control loop did not complete its ticks"; exit 1; }
}
"$HESA" monitor --domain 153 --csv "$tmp/live.csv" --duration 60 --wait 5 --quiet >/dev/null 2>&1 &
mon=$!
"$HESA" run --config config/hesa.yaml --duration 8 --domain 153 >"$tmp/live.out" 2>&1
wait $mon || true
mon=""
echo "== live subscriber"; cat "$tmp/live.out"; check "$tmp/live.out"

"$HESA" monitor --domain 153 --csv "$tmp/stall.csv" --duration 120 --wait 60 --quiet >/dev/null 2>&1 &
mon=$!
"$HESA" run --config config/hesa.yaml --duration 8 --domain 153 >"$tmp/stall.out" 2>&1 &
run=$!
for _ in $(seq 1 300); do  # bounded poll (30 s): the monitor has received something
  [ -f "$tmp/stall.csv" ] && [ "$(wc -l <"$tmp/stall.csv")" -gt 10 ] && break
  sleep 0.1
done
[ "$(wc -l <"$tmp/stall.csv")" -gt 10 ] || { echo "FAIL: the monitor never received"; exit 1; }
kill -STOP $mon
echo "monitor $mon stopped after $(wc -l <"$tmp/stall.csv") rows"
wait $run
rows=$(wc -l <"$tmp/stall.csv")
echo "== stalled subscriber"; cat "$tmp/stall.out"; check "$tmp/stall.out"
grep -q "drives disabled" "$tmp/stall.out" || { echo "FAIL: no clean shutdown"; exit 1; }
echo "monitor csv rows while stopped: $rows"
echo PASS
