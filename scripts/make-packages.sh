#!/usr/bin/env bash
# The Debian packages from built trees: CPack DEB of each build directory's `hesa` into OUT.
#
#   scripts/make-packages.sh OUT BUILD_DIR...     (`make package`: build/release build/arm64)
#
# Each BUILD_DIR must have hesa built (cpack installs the built files, it builds nothing).
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: $0 OUT BUILD_DIR..." >&2; exit 2; }
out=$1
shift
mkdir -p "$out"
for b in "$@"; do
  [ -x "$b/apps/hesa" ] || { echo "make-packages: no built $b/apps/hesa" >&2; exit 1; }
  cpack --config "$b/CPackConfig.cmake" -B "$out" > "$out/cpack.log" 2>&1 ||
    { cat "$out/cpack.log" >&2; echo "make-packages: cpack failed for $b" >&2; exit 1; }
  grep 'generated' "$out/cpack.log" | sed 's/^CPack: - package: /make-packages: /'
done
rm -rf "$out/_CPack_Packages" "$out/cpack.log"
