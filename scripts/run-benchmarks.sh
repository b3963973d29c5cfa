#!/usr/bin/env bash
# Runs every benchmark executable below BUILD_DIR/tests/bench (each area adds its own with
# hesa_bench() in tests/bench/<area>/), one after the other, and keeps each one's JSON results
# in BUILD_DIR/bench-results/<name>.json. Extra arguments go to every benchmark, e.g.
#   scripts/run-benchmarks.sh build/release --benchmark_repetitions=5
# Build first (`make bench` does both). Exit code 1 if any benchmark fails or none is found.
# Reference recordings are found through $HESA_DATA_DIR (default <repo>/../shared/data).
set -euo pipefail

if [ $# -lt 1 ]; then
  echo "usage: $0 BUILD_DIR [benchmark args...]" >&2
  exit 2
fi
build=$1
shift
bench_dir=$build/tests/bench
if [ ! -d "$bench_dir" ]; then
  echo "run-benchmarks: $bench_dir does not exist; build first (make bench, or" \
       "cmake --build $build)" >&2
  exit 1
fi
results=$build/bench-results
mkdir -p "$results"

mapfile -t benches < <(find "$bench_dir" -type f -executable ! -name '*.so' ! -path '*/CMakeFiles/*' | sort)
if [ ${#benches[@]} -eq 0 ]; then
  echo "run-benchmarks: no benchmark executable below $bench_dir" >&2
  exit 1
fi

status=0
for exe in "${benches[@]}"; do
  name=$(basename "$exe")
  echo "== $name ($exe)"
  if ! "$exe" --benchmark_out="$results/$name.json" --benchmark_out_format=json "$@"; then
    echo "== $name: FAILED" >&2
    status=1
  fi
done
echo "run-benchmarks: ${#benches[@]} benchmark executables, results in $results"
exit $status
