#!/bin/bash
# hesa record / hesa imu status / hesa imu emulate end to end: a reference device streams into
# a pty, `hesa record` writes raw-log v1 from it, `hesa imu status` lists it. Asserts content,
# not timing.
set -euo pipefail
hesa=$1
repo=$2
work=$(mktemp -d /tmp/hesa_record_smoke_XXXXXX)
emu_pid=""
cleanup() { [[ -n "$emu_pid" ]] && kill "$emu_pid" 2>/dev/null; wait 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
fail() { echo "record_smoke: $*" >&2; exit 1; }

# The test derives its device file from the default one, which must load.
"$hesa" config check "$repo/config/hesa.yaml" > "$work/check.out" 2>&1 \
  || fail "config/hesa.yaml does not pass 'hesa config check' (not an imu problem): $(cat "$work/check.out")"

python3 - "$repo/config/hesa.yaml" "$work" <<'PY'
import sys
src, work = sys.argv[1], sys.argv[2]
s = open(src).read()
old = "  torso:\n    source: simulated"
assert old in s, "config/hesa.yaml no longer has a simulated torso"
s = s.replace(old, "  torso:\n    source: serial\n    serial_port: %s/torso\n    serial_baud_rate_bps: 1000000" % work, 1)
open(work + "/real.yaml", "w").write(s)
PY

# All devices simulated: nothing to record.
if "$hesa" record --config "$repo/config/hesa.yaml" --output "$work/none.csv" --duration-s 0.1 \
     2> "$work/none.err"; then
  fail "record with only simulated devices exited 0"
fi
grep -q "no device has source serial or i2c" "$work/none.err" || fail "message: $(cat "$work/none.err")"

"$hesa" imu emulate --port "$work/torso" --device-id 0 --baud 1000000 --duration-s 30 \
  > "$work/emulate.log" 2>&1 &
emu_pid=$!
for _ in $(seq 1 500); do [[ -L "$work/torso" ]] && break; sleep 0.01; done
[[ -L "$work/torso" ]] || fail "emulator did not publish $work/torso: $(cat "$work/emulate.log")"

"$hesa" record --config "$work/real.yaml" --output "$work/raw.csv" --duration-s 1 2> "$work/record.err" \
  || fail "record exited non-zero: $(cat "$work/record.err")"
head -1 "$work/raw.csv" | grep -qx "# hesa raw-log v1" || fail "no raw-log magic"
grep -qx "# units: raw" "$work/raw.csv" || fail "no units line"
grep -qx "# accel_range_g: 4" "$work/raw.csv" || fail "no accel range"
grep -qx "t_ns,device,seq,a1x,a1y,a1z,g1x,g1y,g1z,temp1,a2x,a2y,a2z,g2x,g2y,g2z,temp2" "$work/raw.csv" \
  || fail "header"
rows=$(grep -c '^[0-9]*,torso,' "$work/raw.csv" || true)
(( rows > 0 )) || fail "no torso rows"
# The emulated device at rest: chip 1 y = +1 g (8192 at 4 g), chip 2 opposed.
awk -F, '/^[0-9]+,torso,/ { if ($5 != 8192 || $12 != -8192) bad++ } END { exit bad > 0 }' \
  "$work/raw.csv" || fail "values differ from the emulator's"
grep -q "torso .* 0 CRC errors, 0 cut-short frames," "$work/record.err" \
  || fail "summary: $(cat "$work/record.err")"

"$hesa" imu status --config "$work/real.yaml" --duration-s 1.5 > "$work/status.out" || true
grep -q "^torso " "$work/status.out" || fail "status: $(cat "$work/status.out")"
grep -qE "^device +state +rate_hz +samples +lost +crc_err +cut +dups " "$work/status.out" \
  || fail "status header: $(cat "$work/status.out")"
grep -q "serial $work/torso at 1000000 baud" "$work/status.out" || fail "status source"
echo "record_smoke: ok ($rows torso rows)"
