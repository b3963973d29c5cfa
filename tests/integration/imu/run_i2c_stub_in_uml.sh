#!/bin/bash
# Runs the i2c-stub test binary ($1, extra args passed on) inside a user-mode-linux guest with
# the host root mounted read-only, no network, and i2c-core, i2c-dev and
# i2c-stub chip_addr=0x68,0x69 loaded from Debian's user-mode-linux modules. Exit code: the
# test binary's.
set -euo pipefail
binary=$(readlink -f "$1"); shift
uml=$(command -v linux.uml || command -v linux || true)
[[ -n "$uml" ]] || { echo "run_i2c_stub_in_uml: user-mode-linux not installed (apt-get install user-mode-linux)" >&2; exit 1; }
moddir=$(ls -d /usr/lib/uml/modules/*/kernel/drivers/i2c | head -1)
for m in i2c-core i2c-dev i2c-stub; do
  [[ -f "$moddir/$m.ko" ]] || { echo "run_i2c_stub_in_uml: $moddir/$m.ko missing" >&2; exit 1; }
done
work=$(mktemp -d /tmp/hesa_uml_i2c_XXXXXX)
trap 'rm -rf "$work"' EXIT
args=""
for a in "$@"; do args+=" '${a//\'/}'"; done
cat > "$work/init" <<INIT
#!/bin/sh
mount -t proc proc /proc
mount -t sysfs sys /sys
mountpoint -q /dev || mount -t devtmpfs dev /dev
insmod $moddir/i2c-core.ko && insmod $moddir/i2c-dev.ko && insmod $moddir/i2c-stub.ko chip_addr=0x68,0x69 || echo "HESA_GUEST_RC=97"
$binary --gtest_color=no $args
echo "HESA_GUEST_RC=\$?"
echo o > /proc/sysrq-trigger
sleep 10
INIT
chmod +x "$work/init"
log="$work/console.log"
timeout 240 "$uml" mem=256M root=/dev/root rootfstype=hostfs rootflags=/ ro \
  init="$work/init" con0=fd:0,fd:1 con=null < /dev/null > "$log" 2>&1 || true
sed -n '/Run .* as init process/,$p' "$log" | grep -v -e '^sysrq' -e '^reboot:'
rc=$(grep -ao 'HESA_GUEST_RC=[0-9]*' "$log" | tail -1 | cut -d= -f2)
[[ -n "$rc" ]] || { echo "run_i2c_stub_in_uml: guest gave no result; console log:" >&2; tail -30 "$log" >&2; exit 1; }
exit "$rc"
