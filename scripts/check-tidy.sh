#!/usr/bin/env bash
# Static analysis with clang-tidy 14 (Debian's clang-tidy package) over the non-test sources of
# the folders below, with the compile commands of a configured build.
#
#   scripts/check-tidy.sh [BUILD_DIR]     default BUILD_DIR: build/release (configure it first:
#                                         cmake --preset release; it writes compile_commands.json)
#
# Fails (exit 1) on any finding of the checks below, each printed as clang-tidy prints it
# (file:line:column, the check's name in brackets); exit 2 on a tool or usage error.
# Also fails on every function longer than 80 lines in safety/ and controller/
# (readability-function-size; CONVENTIONS.md: short named stages).
set -euo pipefail

folders=(common safety controller estimation gait analysis)

# bugprone-* and performance-*, minus:
#   bugprone-easily-swappable-parameters: fires on every function with two adjacent parameters
#     of one type (t_s, dt_s; two Vec3 of a sample): the units in the names and the types already
#     say which is which, and changing every such signature would not make the code safer.
checks='-*,bugprone-*,performance-*,-bugprone-easily-swappable-parameters'
fail_checks='bugprone-*,performance-*'
size_folders='safety|controller'

tidy=${CLANG_TIDY:-clang-tidy-14}
command -v "$tidy" >/dev/null || tidy=clang-tidy
command -v "$tidy" >/dev/null ||
  { echo "check-tidy: clang-tidy not found (apt-get install clang-tidy)" >&2; exit 2; }
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$root/build/release}" 2>/dev/null && pwd) ||
  { echo "check-tidy: no build directory ${1:-$root/build/release} (cmake --preset release)" >&2; exit 2; }
[ -f "$build/compile_commands.json" ] ||
  { echo "check-tidy: $build/compile_commands.json missing (configure with cmake --preset release)" >&2; exit 2; }

cd "$root"
mapfile -t files < <(git ls-files -- "${folders[@]/%//*.cpp}" | sort)
[ ${#files[@]} -gt 0 ] || { echo "check-tidy: no sources found under ${folders[*]}" >&2; exit 2; }

config="{Checks: '$checks,readability-function-size', WarningsAsErrors: '$fail_checks',
  CheckOptions: [{key: readability-function-size.LineThreshold, value: 80}]}"
header_filter="^$root/($(IFS='|'; echo "${folders[*]}"))/"
out=$(mktemp)
trap 'rm -f "$out"' EXIT
start=$(date +%s)
# Two files at a time (the CI machine has 2 cores). GCC-only warning flags in the compile
# commands are not errors for clang.
set +e
printf '%s\0' "${files[@]}" |
  xargs -0 -P 2 -n 1 "$tidy" -p "$build" --quiet --config="$config" \
    --header-filter="$header_filter" --extra-arg=-Wno-unknown-warning-option >"$out" 2>/dev/null
set -e
elapsed=$(( $(date +%s) - start ))

# One diagnostic = its "file:line:col: warning|error: ... [check]" line plus the source lines
# after it; a header's diagnostic appears once per file that includes it, so print each once.
report() {  # $1 = awk regex a diagnostic's first line must match
  awk -v want="$1" '
    /^[^ ].*:[0-9]+:[0-9]+: (warning|error): / { keep = ($0 ~ want) && !seen[$0]++ }
    /^[^ ].*:[0-9]+:[0-9]+: note: / { }
    keep { print }' "$out"
}
failing=$(report '\[((bugprone|performance)-[a-z0-9-]+(,-warnings-as-errors)?|clang-diagnostic-error)\]$')
sizes=$(report "^$root/($size_folders)/.*\\[readability-function-size\\]$")

n=${#files[@]}
if [ -n "$sizes" ]; then
  echo "check-tidy: functions over 80 lines in safety/ and controller/ ($n files, ${elapsed} s):"
  echo "$sizes" | grep -E '\[readability-function-size\]$' | sed "s|^$root/|  |"
  echo "check-tidy: FAILED: split each function above into named stages of at most 80 lines"
  exit 1
fi
if [ -n "$failing" ]; then
  echo "check-tidy: findings in ${folders[*]} ($n files, ${elapsed} s):"
  echo "$failing" | sed "s|^$root/||"
  echo "check-tidy: FAILED: fix each finding above (or, if a check is wrong for this code," \
       "disable it in scripts/check-tidy.sh with the reason)"
  exit 1
fi
echo "check-tidy: no findings of $checks in ${folders[*]} ($n files, ${elapsed} s)"
