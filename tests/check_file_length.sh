#!/usr/bin/env bash
# Fails if a C++ source file of the repository (.cpp, .hpp, .h; generated code lives in the
# build tree and is not checked) is longer than 400 lines (CONVENTIONS.md: one concept per file; split along meaning).
set -u
root=${1:?usage: check_file_length.sh REPO_ROOT}
limit=400
# Files allowed over the limit (none: keep it so; a file listed here says why).
not_yet=()
cd "$root" || exit 2
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files -- '*.cpp' '*.hpp' '*.h')
else  # a source tree without git: every such file outside build/
  mapfile -t files < <(find . -path ./build -prune -o -type f \( -name '*.cpp' -o -name '*.hpp' \
                         -o -name '*.h' \) -print | sed 's|^\./||')
fi
[ ${#files[@]} -gt 0 ] || { echo "no source files found under $root"; exit 2; }
long=0
for f in "${files[@]}"; do
  [ -f "$f" ] || continue  # deleted in the working tree
  n=$(wc -l < "$f")
  [ "$n" -gt "$limit" ] || continue
  if printf '%s\n' "${not_yet[@]}" | grep -q -x -F "$f"; then
    echo "over $limit lines (listed in $0): $f ($n lines)"
  else
    echo "FAIL: $f has $n lines (at most $limit): split it along its meaning"
    long=$((long + 1))
  fi
done
[ "$long" -eq 0 ] || exit 1
echo "checked ${#files[@]} source files: none over $limit lines"
