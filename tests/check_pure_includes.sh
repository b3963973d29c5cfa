#!/usr/bin/env bash
# Fails if common/, estimation/, gait/, safety/ or the pure part of controller/ (everything but
# controller/runtime/) includes a Linux/POSIX, Fast DDS or YAML header, or a header of a folder
# that may use them (drivers/, config/, apps/, sim/).
set -u
root=${1:?usage: check_pure_includes.sh REPO_ROOT}
cd "$root" || exit 2
forbidden='^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"](linux/|sys/|netinet/|net/|arpa/|unistd\.h|fcntl\.h|termios\.h|poll\.h|pthread\.h|sched\.h|time\.h|signal\.h|dlfcn\.h|fastdds/|fastrtps/|fastcdr/|yaml-cpp/|yaml\.h|drivers/|config/|apps/|sim/|analysis/|CLI/)'
files=$(find common estimation gait safety controller -type f \( -name '*.hpp' -o -name '*.cpp' -o -name '*.h' \) \
        -not -path 'controller/runtime/*' | sort)
[ -n "$files" ] || { echo "no source files found under $root"; exit 2; }
bad=$(grep -nHE "$forbidden" $files)
if [ -n "$bad" ]; then
  echo "pure folders include platform headers (see DESIGN.md, 'Folders'):"
  echo "$bad"
  exit 1
fi
echo "checked $(echo "$files" | wc -l) files in the pure folders: no platform, DDS or YAML includes"
