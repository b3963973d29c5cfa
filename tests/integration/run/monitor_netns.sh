#!/bin/bash
# hesa run (simulated hardware, 10 s) and hesa monitor --csv in a separate process on private
# domain 151, default SHM + 127.0.0.1 transport, both inside a fresh network namespace that has
# only `lo`: >= 99.9 % of the state samples published after the monitor matched arrive, in order,
# up to the run's last tick; the namespace's non-lo tx counters do not move.
# shellcheck source=netns_prelude.sh
source "$(dirname "$0")/netns_prelude.sh"  # strict mode, unshare -n (only lo), cd, $tmp
trap 'rm -rf "$tmp"' EXIT
ifaces=$(ip -o link show | awk -F": " '{ print $2 }' | tr '\n' ' ')
echo "interfaces in the namespace: $ifaces"
[ "$ifaces" = "lo " ] || { echo "FAIL: the namespace has more than lo"; exit 1; }
nonlo_tx() { awk -F'[: ]+' 'NR>2 { n=$2; if (n!="lo") { p+=$12; b+=$11 } } END { print p+0, b+0 }' /proc/net/dev; }
lo_tx() { awk -F'[: ]+' 'NR>2 && $2=="lo" { print $12, $11 }' /proc/net/dev; }
before=$(nonlo_tx)
lo_before=$(lo_tx)
"$HESA" monitor --domain 151 --csv "$tmp/mon.csv" --duration 60 --wait 10 --quiet >/dev/null 2>"$tmp/mon.err" &
mon=$!
"$HESA" run --config config/hesa.yaml --duration 10 --domain 151 >"$tmp/run.out" 2>"$tmp/run.err"
wait "$mon"
after=$(nonlo_tx)
lo_after=$(lo_tx)
cat "$tmp/run.err" "$tmp/run.out" "$tmp/mon.err"
echo "non-lo tx packets/bytes before: $before after: $after; lo tx packets/bytes before: $lo_before after: $lo_after"
[ "$before" = "$after" ] || { echo "FAIL: packets left through a non-loopback interface"; exit 1; }
last=$(sed -n 's/.*last tick \([0-9]*\).*/\1/p' "$tmp/run.out")
published=$(sed -n 's/.*telemetry published \([0-9]*\) state samples.*/\1/p' "$tmp/run.out")
dropped=$(sed -n 's/.* dropped \([0-9]*\) snapshots.*/\1/p' "$tmp/run.out")
[ -n "$last" ] && [ -n "$published" ] || { echo "FAIL: no tick count printed by hesa run"; exit 1; }
awk -F, -v last="$last" -v published="$published" -v dropped="$dropped" '
  NR == 1 { next }
  { t = $1 + 0; if (n > 0 && t <= prev) bad++; if (n == 0) first = t; prev = t; n++ }
  END {
    expected = last - first + 1
    printf "monitor: %d samples, ticks %d..%d, out of order %d; run: last tick %d, published %d, queue drops %d; arrived %.4f %% of the ticks since the first received\n", n, first, prev, bad, last, published, dropped, 100.0 * n / expected
    if (n == 0) { print "FAIL: nothing received"; exit 1 }
    if (bad > 0) { print "FAIL: out of order"; exit 1 }
    if (prev != last) { print "FAIL: the last tick did not arrive"; exit 1 }
    if (first > 1500) { print "FAIL: the monitor matched after tick 1500 (3 s)"; exit 1 }
    if (n < 0.999 * expected) { print "FAIL: fewer than 99.9 % of the samples arrived"; exit 1 }
  }' "$tmp/mon.csv"
echo PASS
