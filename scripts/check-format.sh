#!/usr/bin/env bash
# Checks the C++ formatting (the repository's .clang-format: Google style, 100 columns) with
# clang-format 14 (Debian's clang-format package).
#
#   scripts/check-format.sh            every C++ file added or changed since the base commit
#                                      below (committed, staged or not), as git sees them
#   scripts/check-format.sh FILE...    exactly these files
#
# Exit 0 if all are formatted, 1 listing each file that is not and how to fix it, 2 on a usage
# or tool error. Files older than the base are not checked until they are next changed, so the
# check holds for new work without reformatting the whole tree at once.
set -euo pipefail

# The last commit before formatting was enforced: files changed since are checked.
base=94ba59c

clang_format=${CLANG_FORMAT:-clang-format-14}
command -v "$clang_format" >/dev/null || clang_format=clang-format
command -v "$clang_format" >/dev/null ||
  { echo "check-format: clang-format not found (apt-get install clang-format)" >&2; exit 2; }
version=$("$clang_format" --version)
[[ "$version" == *"version 14."* ]] ||
  echo "check-format: warning: expected clang-format 14, found: $version" >&2

root=$(cd "$(dirname "$0")/.." && pwd)
files=()
if [ $# -gt 0 ]; then
  files=("$@")
else
  cd "$root"
  git rev-parse -q --verify "$base^{commit}" >/dev/null ||
    { echo "check-format: base commit $base not in this repository (a shallow clone?)" >&2; exit 2; }
  # Added, copied, modified or renamed since the base, in commits or in the working tree.
  mapfile -t files < <({ git diff --name-only --diff-filter=ACMR "$base" -- \
                           '*.cpp' '*.hpp' '*.h' '*.cc'
                         git ls-files --others --exclude-standard -- \
                           '*.cpp' '*.hpp' '*.h' '*.cc'; } | sort -u)
fi

bad=()
for f in "${files[@]}"; do
  [ -f "$f" ] || { echo "check-format: no such file: $f" >&2; exit 2; }
  # --style=file finds the .clang-format above the file; a file outside the repository (a test
  # of this script) is checked against the repository's own.
  if ! "$clang_format" --dry-run --Werror --style="file:$root/.clang-format" "$f" \
       >/dev/null 2>&1; then
    bad+=("$f")
  fi
done

if [ ${#bad[@]} -gt 0 ]; then
  echo "check-format: ${#bad[@]} of ${#files[@]} files are not formatted (.clang-format):"
  for f in "${bad[@]}"; do echo "  $f    fix: $clang_format -i '$f'"; done
  exit 1
fi
echo "check-format: ${#files[@]} files formatted"
