#!/bin/bash
# S38: no output overwrites an input (by name, ./name, a symlink or a hard link: the file's
# identity) or an existing file unless --force; a refused command leaves every file as it was.
set -euo pipefail
: "${HESA:?}" "${HESA_SOURCE_DIR:?}"
cd "$HESA_SOURCE_DIR"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$HESA" generate --scenario default_30s --output "$tmp/in.csv" --quiet >/dev/null
sum=$(md5sum <"$tmp/in.csv")
ln -s "$tmp/in.csv" "$tmp/symlink.csv"
ln "$tmp/in.csv" "$tmp/hardlink.csv"
refused() {  # refused WHAT EXPECTED_MESSAGE -- COMMAND...
  local what=$1 msg=$2; shift 3
  set +e; "$@" >"$tmp/out" 2>&1; local code=$?; set -e
  [ "$code" -ne 0 ] || { echo "FAIL: $what: accepted"; exit 1; }
  grep -q -- "$msg" "$tmp/out" || { cat "$tmp/out"; echo "FAIL: $what: message"; exit 1; }
  [ "$(md5sum <"$tmp/in.csv")" = "$sum" ] || { echo "FAIL: $what: the input changed"; exit 1; }
  echo "ok: $what: $(tail -1 "$tmp/out")"
}
for out in "$tmp/in.csv" "$tmp/./in.csv" "$tmp/symlink.csv" "$tmp/hardlink.csv"; do
  refused "replay --output $out" "is the input" -- \
    "$HESA" replay --input "$tmp/in.csv" --output "$out" --quiet --force
done
refused "generate --output F --truth F" "two outputs are the same file" -- \
  "$HESA" generate --scenario default_30s --output "$tmp/g.csv" --truth "$tmp/g.csv" --quiet
echo old >"$tmp/existing.csv"
refused "replay onto an existing file" "exists: give another output path, or --force" -- \
  "$HESA" replay --input "$tmp/in.csv" --output "$tmp/existing.csv" --quiet
[ "$(cat "$tmp/existing.csv")" = old ] || { echo "FAIL: existing file changed"; exit 1; }
refused "generate onto an existing file" "exists" -- \
  "$HESA" generate --scenario default_30s --output "$tmp/existing.csv" --quiet
mkdir -p "$tmp/sim" && echo x >"$tmp/sim/raw.csv"
refused "sim into a folder with outputs" "raw.csv exists" -- \
  "$HESA" sim --output-dir "$tmp/sim" --no-plot --quiet
mkdir -p "$tmp/rec" && echo x >"$tmp/rec/keep"
refused "run --record into a non-empty folder" "exists and is not empty" -- \
  "$HESA" run --duration 1 --domain 174 --record "$tmp/rec" --no-realtime
# --force replaces an existing output (never an input), and the result is complete.
"$HESA" replay --input "$tmp/in.csv" --output "$tmp/existing.csv" --quiet --force >/dev/null
grep -q "^# hesa replay-out v1" "$tmp/existing.csv" || { echo "FAIL: --force did not replace"; exit 1; }
ls "$tmp"/*.partial 2>/dev/null && { echo "FAIL: temporary file left"; exit 1; }
echo PASS
