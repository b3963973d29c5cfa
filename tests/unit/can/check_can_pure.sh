#!/usr/bin/env bash
# drivers/can: only socketcan_bus.cpp may include a Linux/POSIX header (CONVENTIONS.md, "Codecs
# and transports": codecs are pure, the transport is its own small file).
set -u
root=${1:?usage: check_can_pure.sh REPO_ROOT}
cd "$root/drivers/can" || exit 2
forbidden='^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"](linux/|sys/|net/|netinet/|arpa/|unistd\.h|fcntl\.h|poll\.h|pthread\.h|time\.h|signal\.h|yaml-cpp/|fastdds/|CLI/)'
files=$(ls *.hpp *.cpp | grep -v '^socketcan_bus\.cpp$')
[ -n "$files" ] || { echo "no files in drivers/can"; exit 2; }
bad=$(grep -nHE "$forbidden" $files)
if [ -n "$bad" ]; then
  echo "drivers/can files other than socketcan_bus.cpp include platform headers:"
  echo "$bad"
  exit 1
fi
grep -qE '#include <linux/can.h>' socketcan_bus.cpp || { echo "socketcan_bus.cpp no longer includes linux/can.h: update this check"; exit 1; }
echo "checked $(echo "$files" | wc -l) drivers/can files: only socketcan_bus.cpp touches Linux"
