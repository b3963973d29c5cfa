#!/bin/bash
# Soak test of `hesa run` (S38, S17, S32): simulated devices, recording on, `hesa monitor`
# attached, and the recording disk filled at FILL_AT seconds. Checks:
#   - the run ends on its own after the fill with exit code 1 and a message naming the file
#     (S38: recording stops, assistance ramps out, the run ends), never a crash;
#   - memory: the controller's RSS after the first minute (or the first third of a short run)
#     does not grow by more than 2 MiB;
#   - the recording replays exactly (--ticks) up to the cut: nothing was lost before the disk
#     filled;
#   - the loop's timing statistics are printed (wake-up latency, step time), never asserted.
# usage: soak-run.sh HESA DURATION_S FILL_AT_S   (CI: 100 40; the long form: 1800 600)
# Needs root to mount the recording disk (a tmpfs), as in CI.
set -euo pipefail
hesa=${1:?usage: soak-run.sh HESA DURATION_S FILL_AT_S}
duration=${2:?}
fill_at=${3:?}
src=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
mkdir -p "$tmp/disk"
mount -t tmpfs -o size=400m hesa-soak "$tmp/disk" || { echo "soak: FAIL: cannot mount a tmpfs (needs root)"; exit 1; }
cleanup() {
  kill "${mon:-}" 2>/dev/null || true
  umount "$tmp/disk" 2>/dev/null || true
  rm -rf "$tmp"
}
trap cleanup EXIT
domain=$((160 + RANDOM % 60))
"$hesa" monitor --domain "$domain" --csv "$tmp/mon.csv" --quiet >/dev/null 2>"$tmp/mon.err" &
mon=$!
"$hesa" run --config "$src/config/hesa.yaml" --duration "$duration" --domain "$domain" \
  --record "$tmp/disk/rec" >"$tmp/run.out" 2>&1 &
run=$!
echo "soak: hesa run pid $run, ${duration} s, disk filled at ${fill_at} s, monitor on domain $domain"
start=$(date +%s)
filled=0
: >"$tmp/rss"
while kill -0 "$run" 2>/dev/null; do
  now=$(( $(date +%s) - start ))
  rss=$(awk '/^VmRSS/ {print $2}' "/proc/$run/status" 2>/dev/null || true)
  [ -n "$rss" ] && echo "$now $rss" >>"$tmp/rss"
  if [ "$filled" -eq 0 ] && [ "$now" -ge "$fill_at" ]; then
    dd if=/dev/zero of="$tmp/disk/filler" bs=1M 2>/dev/null || true   # until ENOSPC
    filled=1
    echo "soak: disk filled at ${now} s"
  fi
  sleep 2
done
set +e
wait "$run"
code=$?
set -e
ended=$(( $(date +%s) - start ))
grep -v "overrun before tick" "$tmp/run.out" || true
echo "soak: hesa run exited $code after ${ended} s"
[ "$code" -eq 1 ] || { echo "soak: FAIL: exit code $code (expected 1: the recording stopped)"; exit 1; }
grep -q "terminate called\|Aborted" "$tmp/run.out" && { echo "soak: FAIL: crashed"; exit 1; }
grep -q "the recording stopped: $tmp/disk/rec/[a-z_]*\.csv: write failed .*No space left on device" "$tmp/run.out" \
  || { echo "soak: FAIL: no message naming the file and the reason"; exit 1; }
[ "$ended" -lt "$duration" ] || { echo "soak: FAIL: the run did not end after the fill"; exit 1; }
echo "soak: RSS (s KiB), every minute: $(awk '$1 % 60 < 2 {printf "%s:%s ", $1, $2}' "$tmp/rss")"
# Memory after the warm-up: the first minute, or the first third of a short run.
warm=$(( fill_at < 180 ? fill_at / 3 : 60 ))
awk -v warm="$warm" '
  $1 >= warm { if (!base) base = $2; if ($2 > max) max = $2 }
  END {
    if (!base) { print "soak: FAIL: no RSS sample after the warm-up"; exit 1 }
    printf "soak: RSS after %d s: %d KiB, max later %d KiB (growth %d KiB)\n", warm, base, max, max - base
    if (max - base > 2048) { print "soak: FAIL: memory grew"; exit 1 }
  }' "$tmp/rss"
# Nothing lost before the fill: the recording replays exactly up to the cut.
mkdir "$tmp/rec" && cp "$tmp/disk/rec"/* "$tmp/rec/"
"$hesa" replay --config "$src/config/hesa.yaml" --input "$tmp/rec/raw.csv" \
  --ticks "$tmp/rec/ticks.csv" --output "$tmp/replay.csv" --quiet >"$tmp/replay.out" 2>&1 \
  || { cat "$tmp/replay.out"; echo "soak: FAIL: the recording does not replay"; exit 1; }
cat "$tmp/replay.out"
n=$(($(wc -l <"$tmp/replay.csv") - 1))
head -n "$n" "$tmp/rec/replay_out.csv" >"$tmp/recorded.head"
head -n "$n" "$tmp/replay.csv" >"$tmp/replayed.head"
cmp "$tmp/recorded.head" "$tmp/replayed.head" || { echo "soak: FAIL: the replay differs"; exit 1; }
echo "soak: $n ticks ($((n / 500)) s) replay exactly up to the cut; monitor received $(($(wc -l <"$tmp/mon.csv") - 1)) state rows"
echo "soak: PASS"
