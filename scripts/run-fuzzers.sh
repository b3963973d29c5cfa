#!/usr/bin/env bash
# Builds the `fuzz` preset (clang + libFuzzer + ASan) and runs every fuzzer of tests/fuzz,
# seeded with its corpus folders. New inputs go to build/fuzz/corpus/<name>/ (the seed folders
# in the repository are never written); a crash leaves build/fuzz/crash-* (or leak-*, timeout-*,
# oom-*) and makes this script fail. Each fuzzer's output is kept in build/fuzz/logs/<name>.log;
# the summary at the end names every failed fuzzer, its artifact and the head of its report.
#
#   scripts/run-fuzzers.sh [SECONDS_PER_FUZZER (default 30)] [FUZZER_NAME ...]
#
# Exploratory (make fuzz): random libFuzzer seed, bounded by time.
# Reproducible (CI): HESA_FUZZ_SEED=N HESA_FUZZ_RUNS=M fix the mutation seed and the number of
# inputs, so a CI machine runs exactly the inputs a developer ran here (SECONDS stays a
# backstop). HESA_FUZZ_TIMEOUT (default 2 s): an input taking longer is a finding.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
shift || true
only=("$@")
timeout_s=${HESA_FUZZ_TIMEOUT:-2}
extra=()
[ -n "${HESA_FUZZ_SEED:-}" ] && extra+=("-seed=${HESA_FUZZ_SEED}")
[ -n "${HESA_FUZZ_RUNS:-}" ] && extra+=("-runs=${HESA_FUZZ_RUNS}")

cmake --preset fuzz >/dev/null
cmake --build build/fuzz --target hesa_fuzzers -j2
mkdir -p build/fuzz/logs

failed=()
while IFS=$'\t' read -r name exe seeds; do
  [ -n "$name" ] || continue
  if [ ${#only[@]} -gt 0 ] && [[ ! " ${only[*]} " == *" $name "* ]]; then continue; fi
  work=build/fuzz/corpus/$name
  if [ -n "${HESA_FUZZ_RUNS:-}" ]; then
    # Reproducible runs start from the seed folders alone, not from inputs found earlier.
    work=build/fuzz/corpus-fixed/$name
    rm -rf "$work"
  fi
  log=build/fuzz/logs/$name.log
  mkdir -p "$work" "build/fuzz/artifacts/$name"
  echo "== $name: ${seconds}s max${HESA_FUZZ_RUNS:+, ${HESA_FUZZ_RUNS} runs}${HESA_FUZZ_SEED:+, seed ${HESA_FUZZ_SEED}}, seeds: ${seeds:-none}"
  # shellcheck disable=SC2086
  if (cd build/fuzz && "$exe" -max_total_time="$seconds" -timeout="$timeout_s" -rss_limit_mb=2048 \
        -max_len=65536 -print_final_stats=1 -artifact_prefix="artifacts/$name/" \
        "${extra[@]}" "../../$work" $seeds) >"$log" 2>&1; then
    echo "   $(grep -E '^Done [0-9]+ runs' "$log" | tail -1)"
  else
    echo "== $name: FAILED (log $log)"
    failed+=("$name")
  fi
done < build/fuzz/fuzzers.txt

if [ ${#failed[@]} -eq 0 ]; then
  echo "== fuzzers: all passed"
  exit 0
fi
{
  echo "== fuzzers FAILED: ${failed[*]}"
  for name in "${failed[@]}"; do
    echo "---- $name: artifacts: $(ls build/fuzz/artifacts/"$name" 2>/dev/null | tr '\n' ' ')"
    # The report: from the first sanitizer/libFuzzer error line on, at most 40 lines.
    grep -n -m1 -E 'ERROR:|==[0-9]+==|ALARM|out-of-memory|fuzz_[a-z_]+: ' "build/fuzz/logs/$name.log" >/dev/null &&
      sed -n "$(grep -n -m1 -E 'ERROR:|==[0-9]+==|ALARM|out-of-memory|fuzz_[a-z_]+: ' "build/fuzz/logs/$name.log" | cut -d: -f1),+40p" \
        "build/fuzz/logs/$name.log" || tail -40 "build/fuzz/logs/$name.log"
    echo "---- reproduce: (cd build/fuzz && ./fuzz/$name artifacts/$name/<file>)"
  done
} >&2
exit 1
