#!/bin/bash
# hesa monitor warns when more than one controller publishes on its domain: first one `hesa run`
# (no warning), then two on the same private domain 160 (the warning names the count and the
# domain, at once and in the summary). Real processes, default SHM + 127.0.0.1 transport, inside
# `unshare -n` (only lo).
# shellcheck source=netns_prelude.sh
source "$(dirname "$0")/netns_prelude.sh"  # strict mode, unshare -n (only lo), cd, $tmp
trap 'rm -rf "$tmp"' EXIT
run() { "$HESA" run --config config/hesa.yaml --duration 5 --domain 160 --no-realtime --quiet \
  >"$tmp/run$1.out" 2>&1; }

"$HESA" monitor --domain 160 --duration 4 --wait 5 --quiet >/dev/null 2>"$tmp/mon1.err" &
mon=$!
run 1
wait "$mon"
cat "$tmp/mon1.err"
grep -q "received [1-9][0-9]* state samples from 1 writer" "$tmp/mon1.err" ||
  { cat "$tmp/run1.out"; echo "FAIL: one controller: no samples from one writer"; exit 1; }
grep -q WARNING "$tmp/mon1.err" && { echo "FAIL: one controller: warned"; exit 1; }

"$HESA" monitor --domain 160 --duration 4 --wait 5 --quiet >/dev/null 2>"$tmp/mon2.err" &
mon=$!
run 2 &
r2=$!
run 3
wait "$r2"
wait "$mon"
cat "$tmp/mon2.err"
grep -q "WARNING: 2 writers publish rt/hesa/state on domain 160" "$tmp/mon2.err" ||
  { echo "FAIL: two controllers on one domain: no warning"; exit 1; }
grep -q "WARNING: up to 2 writers published on domain 160" "$tmp/mon2.err" ||
  { echo "FAIL: two controllers: the summary does not say it"; exit 1; }
echo PASS
