#!/usr/bin/env bash
# Builds the `fuzz` preset (clang + libFuzzer + ASan) and runs every fuzzer of tests/fuzz for a
# bounded time, seeded with its corpus folders. New inputs go to build/fuzz/corpus/<name>/ (the
# seed folders in the repository are never written); a crash leaves build/fuzz/crash-* and makes
# this script fail.
#   scripts/run-fuzzers.sh [SECONDS_PER_FUZZER (default 30)] [FUZZER_NAME ...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
shift || true
only=("$@")

cmake --preset fuzz >/dev/null
cmake --build build/fuzz --target hesa_fuzzers -j2

status=0
while IFS=$'\t' read -r name exe seeds; do
  [ -n "$name" ] || continue
  if [ ${#only[@]} -gt 0 ] && [[ ! " ${only[*]} " == *" $name "* ]]; then continue; fi
  work=build/fuzz/corpus/$name
  mkdir -p "$work"
  echo "== $name: ${seconds}s, seeds: ${seeds:-none}"
  # -timeout: an input taking over 2 s is a finding (the parse must be time-bounded).
  # shellcheck disable=SC2086
  if ! (cd build/fuzz && "$exe" -max_total_time="$seconds" -timeout=2 -rss_limit_mb=2048 \
          -max_len=65536 -print_final_stats=1 "../../$work" $seeds); then
    echo "== $name: FAILED (see the crash-* file in build/fuzz)"
    status=1
  fi
done < build/fuzz/fuzzers.txt
exit $status
