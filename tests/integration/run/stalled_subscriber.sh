#!/bin/bash
# S17: a stalled subscriber does not change the control loop. The state topic is made reliable
# (telemetry.state_reliability: reliable, a deployment's choice for a recording monitor) and
# `hesa monitor --reliable` subscribes, so a subscriber that stops acknowledging holds the
# writer back for real: two runs of 10 s on private domain 153, inside `unshare -n` (only lo).
#  - live: the monitor keeps taking.
#  - stalled: the monitor is stopped with SIGSTOP ~1 s in and resumed with SIGCONT ~6.5 s later;
#    the writer's keep-all history (500 samples) fills, each write waits
#    telemetry.state_max_blocking_s (50 ms) and fails, the telemetry thread falls behind, the
#    1024-snapshot SPSC queue fills and the control thread drops (and counts) snapshots.
# Asserted (deterministic): in both runs the control thread blocked only in its sleeps: its
# voluntary context switches in the loop (getrusage(RUSAGE_THREAD), printed by hesa run) are no
# more than its clock_nanosleep calls, so it never waited on a lock, a futex, a socket or the
# queue (strace_control_thread.sh shows its system calls; strace is not attached here because
# its stops would distort the timing being compared); the stalled run counted refused writes > 0 and dropped snapshots > 0 (the queue-full path ran); both
# runs complete their ticks (ticks + missed periods = 10 s of periods + the wind-down) and shut
# down cleanly; the live reliable monitor received every tick from its first one to the run's
# last (when that run dropped nothing). The two runs' timing statistics are printed side by side,
# not asserted (shared VM).
# shellcheck source=netns_prelude.sh
source "$(dirname "$0")/netns_prelude.sh"  # strict mode, unshare -n (only lo), cd, $tmp
mon=""
run=""
trap '[ -n "$mon" ] && { kill -CONT $mon; kill $mon; } 2>/dev/null; [ -n "$run" ] && kill $run 2>/dev/null; rm -rf "$tmp"' EXIT
sed 's|^  state_reliability: best_effort\b|  state_reliability: reliable|' config/hesa.yaml >"$tmp/hesa.yaml"
grep -q "^  state_reliability: reliable" "$tmp/hesa.yaml" || { echo "FAIL: could not set state_reliability"; exit 1; }

field() { sed -n "$2" "$1"; }
one_run() {  # $1: live | stalled
  local name=$1
  "$HESA" monitor --domain 153 --reliable --csv "$tmp/$name.csv" --duration 120 --wait 4 --quiet \
    >/dev/null 2>"$tmp/$name.mon" &
  mon=$!
  "$HESA" run --config "$tmp/hesa.yaml" --duration 10 --domain 153 >"$tmp/$name.out" 2>&1 &
  run=$!
  for _ in $(seq 1 300); do  # bounded poll (30 s): the monitor has received
    [ -f "$tmp/$name.csv" ] && [ "$(wc -l <"$tmp/$name.csv")" -gt 10 ] && break
    sleep 0.1
  done
  [ "$(wc -l <"$tmp/$name.csv")" -gt 10 ] || { echo "FAIL: the monitor never received"; exit 1; }
  if [ "$name" = stalled ]; then
    kill -STOP $mon
    echo "monitor $mon stopped after $(wc -l <"$tmp/$name.csv") rows"
  fi
  if [ "$name" = stalled ]; then
    sleep 6.5  # the stall: history full after ~1 s, queue full ~2 s later, then drops
    kill -CONT $mon
    echo "monitor resumed"
  fi
  local rc=0
  wait $run || rc=$?
  run=""
  wait $mon || true
  mon=""
  echo "== $name subscriber (exit $rc)"
  cat "$tmp/$name.out" "$tmp/$name.mon"
  [ $rc -eq 0 ] || { echo "FAIL: hesa run exit $rc"; exit 1; }
  grep -q "drives disabled" "$tmp/$name.out" || { echo "FAIL: no clean shutdown"; exit 1; }
  local ticks missed total
  ticks=$(field "$tmp/$name.out" 's/^hesa run: ticks \([0-9]*\),.*/\1/p')
  missed=$(field "$tmp/$name.out" 's/.*missed periods \([0-9]*\),.*/\1/p')
  total=$((ticks + missed))
  echo "$name: ticks $ticks + missed $missed = $total (expected 5000 .. 5655: 10 s at 500 Hz + wind-down <= 1.3 s)"
  [ "$total" -ge 5000 ] && [ "$total" -le 5655 ] || { echo "FAIL: control loop did not complete its ticks"; exit 1; }
  local vol sleeps
  vol=$(field "$tmp/$name.out" 's/.*its loop: \([0-9]*\) voluntary context switches.*/\1/p')
  sleeps=$(field "$tmp/$name.out" 's/.*voluntary context switches for \([0-9]*\) sleeps.*/\1/p')
  echo "$name: control thread blocked $vol times in $sleeps sleeps"
  [ -n "$vol" ] && [ "$sleeps" -gt 4000 ] || { echo "FAIL: no context-switch figures"; exit 1; }
  [ "$vol" -le "$sleeps" ] || { echo "FAIL: the control thread blocked outside its sleep"; exit 1; }
}

one_run live
one_run stalled

dropped() { field "$1" 's/.* dropped \([0-9]*\) snapshots.*/\1/p'; }
refused() { field "$1" 's/.* state samples (\([0-9]*\) refused).*/\1/p'; }
echo "live: refused $(refused "$tmp/live.out"), dropped $(dropped "$tmp/live.out"); stalled: refused $(refused "$tmp/stalled.out"), dropped $(dropped "$tmp/stalled.out")"
[ "$(refused "$tmp/stalled.out")" -gt 0 ] || { echo "FAIL: the stalled reader never held the reliable writer back"; exit 1; }
[ "$(dropped "$tmp/stalled.out")" -gt 0 ] || { echo "FAIL: the telemetry queue never filled: the drop path did not run"; exit 1; }

# Reliable delivery to the live monitor: every tick from its first to the run's last.
if [ "$(dropped "$tmp/live.out")" -eq 0 ] && [ "$(refused "$tmp/live.out")" -eq 0 ]; then
  last=$(field "$tmp/live.out" 's/.*last tick \([0-9]*\).*/\1/p')
  awk -F, -v last="$last" 'NR == 1 { next } { t = $1 + 0; if (n > 0 && t != prev + 1) gap++; if (n == 0) first = t; prev = t; n++ }
    END { printf "live monitor: ticks %d..%d, %d samples, %d gaps (run last tick %d)\n", first, prev, n, gap, last
          exit !(gap == 0 && prev == last) }' "$tmp/live.csv" || { echo "FAIL: reliable delivery lost samples"; exit 1; }
else
  echo "live run dropped or refused samples (loaded machine): reliable completeness not checked"
fi

echo "== timing, live vs stalled (printed, not asserted)"
for k in "wake-up latency" "step time" "sample-to-CAN-frame"; do
  printf "%-22s live:    %s\n" "$k" "$(grep "^hesa run: $k" "$tmp/live.out" | sed 's/^hesa run: [a-zA-Z -]*\(median\)/\1/')"
  printf "%-22s stalled: %s\n" "" "$(grep "^hesa run: $k" "$tmp/stalled.out" | sed 's/^hesa run: [a-zA-Z -]*\(median\)/\1/')"
done
printf "overruns               live: %s   stalled: %s\n" "$(field "$tmp/live.out" 's/.*overruns \([0-9]*\),.*/\1/p')" "$(field "$tmp/stalled.out" 's/.*overruns \([0-9]*\),.*/\1/p')"
echo PASS
