# Sourced first by the run tests that talk DDS: strict mode, the two variables ctest passes
# (HESA, HESA_SOURCE_DIR), then it re-executes the calling script inside a fresh network
# namespace that has only `lo` (`unshare -n`; nothing can leave the machine), brings lo up,
# changes to the source folder and makes the scratch folder $tmp (the caller sets its own trap).
set -euo pipefail
: "${HESA:?}" "${HESA_SOURCE_DIR:?}"
if [ -z "${HESA_IN_NETNS:-}" ]; then
  exec unshare -n env HESA_IN_NETNS=1 bash "$0" "$@"
fi
ip link set lo up
cd "$HESA_SOURCE_DIR"
tmp=$(mktemp -d)
