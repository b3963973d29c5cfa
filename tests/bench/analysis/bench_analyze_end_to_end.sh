#!/usr/bin/env bash
# The analysis speed target, as a user runs it: `hesa analyze` (read + convert + fuse + analysis +
# report + PNG plots + --suggest-config) on a one-hour 1 kHz static log of three dual-/single-
# chip devices (977 MB CSV, `hesa generate --scenario static_1h --rate-hz 1000 --seed 1`).
#   tests/bench/analysis/bench_analyze_end_to_end.sh BUILD_DIR [RUNS] [HESA_BINARY]
# Generates the log once into $HESA_BENCH_DIR (default /tmp/hesa-bench), then runs the command
# RUNS times (default 3) and prints per run: wall, user and system CPU time (bash `time`), and
# the 1-minute load average before and after (the machine is shared: wall time depends on it).
# HESA_BINARY (default BUILD_DIR/apps/hesa) lets the same runs time another build.
set -euo pipefail
build=${1:?usage: $0 BUILD_DIR [RUNS] [HESA_BINARY]}
runs=${2:-3}
hesa=${3:-$build/apps/hesa}
root=$(cd "$(dirname "$0")/../../.." && pwd)
dir=${HESA_BENCH_DIR:-/tmp/hesa-bench}
log=$dir/static_1h_1k.csv
mkdir -p "$dir"
[ -x "$hesa" ] || { echo "$0: $hesa not found; build the hesa target first" >&2; exit 1; }
if [ ! -s "$log" ]; then
  echo "generating $log (about a minute) ..."
  "$build/apps/hesa" generate --scenario static_1h --rate-hz 1000 --seed 1 --quiet --output "$log.tmp"
  mv "$log.tmp" "$log"
fi
cat "$log" > /dev/null  # in the page cache, as for a log that was just recorded or copied
echo "hesa: $hesa; log: $log ($(du -m "$log" | cut -f1) MiB); $(nproc) CPUs"
TIMEFORMAT='%R %U %S'
for i in $(seq 1 "$runs"); do
  out=$(mktemp -d "$dir/report.XXXXXX")
  load_before=$(cut -d' ' -f1 /proc/loadavg)
  t=$( { time "$hesa" analyze --config "$root/config/hesa.yaml" --input "$log" --device torso \
           --output "$out" --suggest-config > /dev/null 2> "$out.stderr.txt"; } 2>&1 )
  load_after=$(cut -d' ' -f1 /proc/loadavg)
  read -r wall user sys <<< "$t"
  cpu=$(awk -v u="$user" -v s="$sys" 'BEGIN { printf "%.2f", u + s }')
  echo "run $i: wall ${wall} s, CPU ${cpu} s (user ${user}, sys ${sys}), load ${load_before} -> ${load_after}"
  echo "       $(tail -n 1 "$out.stderr.txt")"
  [ -s "$out/report.md" ] && [ -s "$out/allan_acc.png" ] || { echo "run $i: no report" >&2; exit 1; }
  rm -rf "$out" "$out.stderr.txt"
done
