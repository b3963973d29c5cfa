#!/usr/bin/env bash
# scripts/check-format.sh fails on a badly formatted file (naming it and the fix) and passes on
# a well formatted one; both are written to a temporary directory, not into the source tree.
set -euo pipefail
root=${1:?usage: check_format_test.sh REPO_ROOT}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir "$tmp/a dir"
bad="$tmp/a dir/badly formatted.cpp"
good="$tmp/a dir/well_formatted.cpp"
printf 'int  main( ) {return 0 ;}\n' > "$bad"
printf '#include <cstdio>\n\nint main() {\n  std::puts("ok");\n  return 0;\n}\n' > "$good"

set +e
out=$(bash "$root/scripts/check-format.sh" "$bad" 2>&1); rc=$?
set -e
echo "$out"
[ "$rc" -eq 1 ] || { echo "FAIL: a badly formatted file gave exit $rc, not 1"; exit 1; }
[[ "$out" == *"$bad"*"clang-format"*"-i"* ]] ||
  { echo "FAIL: the message does not name the file and the fix"; exit 1; }

set +e
out=$(bash "$root/scripts/check-format.sh" "$good" 2>&1); rc=$?
set -e
echo "$out"
[ "$rc" -eq 0 ] || { echo "FAIL: a well formatted file gave exit $rc, not 0"; exit 1; }

set +e
out=$(bash "$root/scripts/check-format.sh" "$good" "$bad" 2>&1); rc=$?
set -e
[ "$rc" -eq 1 ] && [[ "$out" == *"1 of 2 files"* ]] ||
  { echo "FAIL: one bad file of two was not reported as such: $out"; exit 1; }
echo "PASS: bad file refused, good file accepted"
