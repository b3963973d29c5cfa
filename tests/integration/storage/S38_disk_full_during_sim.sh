#!/bin/bash
# S38: the output disk fills up during `hesa sim`: no crash, exit code 1, the message names the
# file, the tick and the reason; assistance was ramped out before the run ended.
set -euo pipefail
: "${HESA:?}" "${HESA_SOURCE_DIR:?}"
cd "$HESA_SOURCE_DIR"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/full_disk.sh"
mount_small_disk 3m
set +e
"$HESA" sim --config config/hesa.yaml --output-dir "$tmp/full/sim" --no-plot --quiet \
  >"$tmp/sim.out" 2>&1
code=$?
set -e
cat "$tmp/sim.out"
[ "$code" -eq 1 ] || { echo "FAIL: exit code $code, expected 1"; exit 1; }
grep -q "terminate called\|Aborted" "$tmp/sim.out" && { echo "FAIL: crashed"; exit 1; }
grep -q "the recording stopped early ($tmp/full/sim/[a-z_]*\.csv: write failed .* at tick [0-9]*: No space left on device): assistance was ramped out" "$tmp/sim.out" \
  || { echo "FAIL: no message naming the file, tick and reason"; exit 1; }
echo PASS
