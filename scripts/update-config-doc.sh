#!/usr/bin/env bash
# Regenerates the key reference in docs/config.md from the schema (`hesa config schema
# --markdown`), between the BEGIN/END GENERATED markers. The test ConfigDoc.DocsConfigMdMatchesTheSchema
# fails when the two differ.  Usage: scripts/update-config-doc.sh [PATH_TO_HESA]
set -euo pipefail
cd "$(dirname "$0")/.."
hesa=${1:-build/release/apps/hesa}
if [ ! -x "$hesa" ]; then
  cmake --preset release >/dev/null
  cmake --build build/release --target hesa -j2
fi
doc=docs/config.md
begin='<!-- BEGIN GENERATED: hesa config schema --markdown -->'
end='<!-- END GENERATED -->'
generated=$(mktemp)
trap 'rm -f "$generated"' EXIT
"$hesa" config schema --markdown > "$generated"
python3 - "$doc" "$generated" "$begin" "$end" <<'PY'
import sys
doc, gen, begin, end = sys.argv[1:]
text = open(doc, encoding="utf-8").read()
b = text.index(begin) + len(begin) + 1
e = text.index(end)
open(doc, "w", encoding="utf-8").write(text[:b] + open(gen, encoding="utf-8").read() + text[e:])
PY
echo "updated $doc"
