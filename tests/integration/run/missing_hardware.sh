#!/bin/bash
# Real hardware configured but absent: hesa run exits 1 with a message naming the key, the
# device or interface, and what to do.
set -uo pipefail
: "${HESA:?}" "${HESA_SOURCE_DIR:?}"
cd "$HESA_SOURCE_DIR"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sed 's|^    source: simulated.*|    source: serial\n    serial_port: /dev/hesa-missing-imu|' config/hesa.yaml >"$tmp/imu.yaml"
"$HESA" run --config "$tmp/imu.yaml" --duration 1 --domain 154 >"$tmp/out" 2>&1
rc=$?
cat "$tmp/out"
[ $rc -eq 1 ] || { echo "FAIL: exit $rc, expected 1"; exit 1; }
grep -q "devices.torso.serial_port: /dev/hesa-missing-imu: No such file or directory: connect the torso yIMU" "$tmp/out" || { echo "FAIL: message"; exit 1; }

sed -e 's|^    source: simulated.*|    source: serial\n    serial_port: /dev/null|' \
    -e 's|protocol: simulated|protocol: ak_mit|' \
    -e 's|can_interface: vcan0|can_interface: hesamissing0|' config/hesa.yaml >"$tmp/can.yaml"
"$HESA" run --config "$tmp/can.yaml" --duration 1 --domain 154 >"$tmp/out" 2>&1
rc=$?
cat "$tmp/out"
[ $rc -eq 1 ] || { echo "FAIL: exit $rc, expected 1"; exit 1; }
grep -q "actuators.can_interface: .*hesamissing0.*ip link set hesamissing0 up" "$tmp/out" || { echo "FAIL: message"; exit 1; }
echo PASS
