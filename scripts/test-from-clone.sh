#!/usr/bin/env bash
# The README's `make test`, from a fresh clone of this repository's HEAD placed where a
# newcomer's checkout may be: under /tmp, in a directory whose path contains a space, with the
# source tree read-only and the build tree in a separate directory.
#
#   scripts/test-from-clone.sh [DIR]
#
# DIR (default: a new directory under /tmp) receives "src" (the clone; its path has the space
# when DIR has one, else "hesa clone/src") and "build" (the build tree). The read-only source is
# a read-only bind mount in a private mount namespace (`unshare -m`, so it needs root, as the
# network-namespace tests do); "build" is bind-mounted at src/build, where the Makefile builds.
# The clone has no ../shared/data beside it: HESA_DATA_DIR (default: this checkout's
# ../shared/data) names the reference recordings. Only committed work is tested.
# The last lines are ctest's summary; the exit code is make's.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
data=${HESA_DATA_DIR:-$here/../shared/data}
[ -d "$data" ] || { echo "test-from-clone: no reference data at $data (set HESA_DATA_DIR)" >&2; exit 1; }
data=$(cd "$data" && pwd)

if [ $# -gt 0 ]; then
  root=$1
else
  root="$(mktemp -d /tmp/hesa-ci.XXXXXX)/hesa clone"
fi
src="$root/src"
build="$root/build"
[ ! -e "$src" ] || { echo "test-from-clone: $src exists; give a new DIR" >&2; exit 1; }
mkdir -p "$root" "$build"
git clone -q --no-checkout "$here" "$src"
git -C "$src" checkout -q --detach "$(git -C "$here" rev-parse HEAD)"
mkdir "$src/build"
echo "test-from-clone: $(git -C "$src" log -1 --format='%h %s' | cut -c1-80)"
echo "test-from-clone: source $src (read-only), build $build, data $data"

# Inside the namespace: the source tree read-only, the build tree writable at src/build.
# CCACHE_BASEDIR/NOHASHDIR let a compiler cache (if the caller uses one) match earlier builds
# of the same files from other paths.
export HESA_DATA_DIR=$data CCACHE_BASEDIR=$src CCACHE_NOHASHDIR=1
exec unshare -m bash -euo pipefail -c '
  src=$1 build=$2
  mount --make-rprivate /
  mount --bind "$src" "$src"
  mount -o remount,ro,bind "$src"
  mount --bind "$build" "$src/build"
  if touch "$src/.write-probe" 2>/dev/null; then
    echo "test-from-clone: the source tree is still writable" >&2; exit 1
  fi
  cd "$src"
  make test
' test-from-clone "$src" "$build"
