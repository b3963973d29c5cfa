#!/bin/bash
# Device health on rt/hesa/health: hesa run (simulated wearer, 6 s) publishes it from its
# telemetry thread, hesa monitor --health-csv records it in a separate process; private domain
# 157, default SHM + 127.0.0.1 transport, inside `unshare -n` (only lo). Asserted per device
# (torso, thigh_left, thigh_right): health samples arrive at the configured modest rate (10 Hz:
# at least 20 in 6 s, not more than the state samples); the figures are the simulated wearer's,
# which are deterministic: one sample per device per tick (samples = tick + 1, rate 500 Hz on the
# tick clock), no sample lost, no CRC error, not stale (S12's 20 ms), and the newest sample's
# age within one period plus 0.5 ms of 0 (the simulated wearer stamps a tick's samples at the
# end of its step, so the age is slightly negative: -2.0 .. -2.3 ms at 500 Hz).
# shellcheck source=netns_prelude.sh
source "$(dirname "$0")/netns_prelude.sh"  # strict mode, unshare -n (only lo), cd, $tmp
trap 'rm -rf "$tmp"' EXIT
"$HESA" monitor --domain 157 --csv "$tmp/state.csv" --health-csv "$tmp/health.csv" --duration 60 \
  --wait 5 --quiet >/dev/null 2>"$tmp/mon.err" &
mon=$!
"$HESA" run --config config/hesa.yaml --duration 6 --domain 157 >"$tmp/run.out" 2>"$tmp/run.err"
wait "$mon"
cat "$tmp/run.err" "$tmp/run.out" "$tmp/mon.err"
head -1 "$tmp/health.csv"
[ "$(head -1 "$tmp/health.csv")" = "tick,stamp_ns,device,connected,rate_hz,samples,lost,dropped,crc_errors,last_sample_age_ms,stale" ] \
  || { echo "FAIL: health CSV header"; exit 1; }
published=$(sed -n 's/.*device health published \([0-9]*\) samples.*/\1/p' "$tmp/run.out")
state_rows=$(($(wc -l <"$tmp/state.csv") - 1))
echo "run published $published health samples; monitor: $(($(wc -l <"$tmp/health.csv") - 1)) health rows, $state_rows state rows"
sed -n '2,4p' "$tmp/health.csv"
awk -F, -v state_rows="$state_rows" '
  NR == 1 { next }
  # The very first ticks: a device whose first sample is still in flight (it arrives after its
  # period boundary) has none yet (age -1, stale).
  $1 < 3 && $10 == -1 && $11 == 1 { next }
  {
    d = $3; n[d]++
    if ($4 != 1) { printf "FAIL: %s not connected at tick %s\n", d, $1; bad++ }
    # One sample per period of the run (ticks follow the real clock: a missed period is caught
    # up with two samples in one tick); the latest one may still be in flight (it arrives after
    # its period boundary and waits for the next tick).
    if ($6 < $1) { printf "FAIL: %s samples %s at tick %s (one per period expected)\n", d, $6, $1; bad++ }
    # Over the ~100 ms between health samples on the real clock: 500 Hz within two samples.
    if (n[d] > 1 && ($5 < 480 || $5 > 520)) { printf "FAIL: %s rate %s Hz at tick %s\n", d, $5, $1; bad++ }
    if ($7 != 0 || $8 != 0 || $9 != 0) { printf "FAIL: %s lost/dropped/crc %s/%s/%s\n", d, $7, $8, $9; bad++ }
    # Never negative: a tick only takes samples stamped at or before its own time.
    if ($10 < 0 || $10 > 4.5) { printf "FAIL: %s last sample age %s ms\n", d, $10; bad++ }
    if ($11 != 0) { printf "FAIL: %s stale at tick %s\n", d, $1; bad++ }
    if (n[d] > 1 && $1 <= last[d]) { printf "FAIL: %s ticks not increasing\n", d; bad++ }
    last[d] = $1
  }
  END {
    for (d in n) printf "%s: %d health samples, last at tick %d\n", d, n[d], last[d]
    split("torso thigh_left thigh_right", want, " ")
    for (i in want) {
      if (n[want[i]] < 20) { printf "FAIL: %s: %d health samples (10 Hz for 6 s expected)\n", want[i], n[want[i]]; bad++ }
      if (n[want[i]] > state_rows) { printf "FAIL: %s: more health samples than state samples\n", want[i]; bad++ }
    }
    if (length(n) != 3) { print "FAIL: expected exactly 3 devices"; bad++ }
    exit bad > 0
  }' "$tmp/health.csv" || exit 1
echo PASS
