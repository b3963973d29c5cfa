#!/usr/bin/env bash
# Runs one command inside a User-Mode Linux guest (Debian's user-mode-linux package) that has a
# real kernel CAN stack / i2c-stub, and propagates its output and exit code. See
# docs/guest-kernel.md.
#
#   run-in-uml.sh [--modules m1,m2,...] [--vcan NAME]... [--setup 'shell cmd']...
#                 [--env NAME]... [--mem 256M] [--timeout SECONDS] [--] COMMAND [ARGS...]
#
# The guest mounts the host's root read-only (hostfs), has no network device (no eth=; checked
# inside the guest: only `lo` may exist), loads the modules with modprobe from the UML modules
# directory, creates the vcan interfaces, runs --setup commands, then COMMAND in the current
# directory. COMMAND's stdout/stderr are printed on the host and its exit code is this script's
# exit code. If the guest cannot boot or set up, this script FAILS (exit 1) and says why; it never
# reports a skip. The guest's writable scratch space is a tmpfs at /dev/hesa-guest (inside the
# guest's own devtmpfs, so it hides nothing of the host: /tmp, /run and any checkout stay
# visible); TMPDIR and HOME point there, and $HESA_GUEST_MODROOT is the module root for
# `modprobe -d` in --setup commands.
set -euo pipefail

die() { echo "run-in-uml: FAIL: $*" >&2; exit 1; }

modules=()
vcans=()
setups=()
envs=()
mem=256M
timeout_s=120
while [ $# -gt 0 ]; do
  case "$1" in
    --modules) IFS=',' read -r -a more <<< "${2:?--modules needs a list}"; modules+=("${more[@]}"); shift 2 ;;
    --vcan) vcans+=("${2:?--vcan needs a name}"); shift 2 ;;
    --setup) setups+=("${2:?--setup needs a command}"); shift 2 ;;
    --env) envs+=("${2:?--env needs a name}"); shift 2 ;;
    --mem) mem="${2:?}"; shift 2 ;;
    --timeout) timeout_s="${2:?}"; shift 2 ;;
    --) shift; break ;;
    -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
    -*) echo "run-in-uml: unknown option $1 (see --help)" >&2; exit 2 ;;
    *) break ;;
  esac
done
[ $# -gt 0 ] || { echo "run-in-uml: no command given (see --help)" >&2; exit 2; }

kernel="${HESA_UML_KERNEL:-}"
if [ -z "$kernel" ]; then
  for k in /usr/bin/linux.uml /usr/bin/linux; do
    if [ -x "$k" ]; then kernel=$k; break; fi
  done
fi
[ -n "$kernel" ] && [ -x "$kernel" ] ||
  die "no User-Mode Linux kernel (/usr/bin/linux.uml): install Debian's user-mode-linux (scripts/install-deps.sh)"
moddir_base=/usr/lib/uml/modules
if [ ${#modules[@]} -gt 0 ]; then
  [ -d "$moddir_base" ] || die "no UML modules directory $moddir_base (package user-mode-linux)"
  command -v modprobe >/dev/null ||
    die "modprobe not found on the host root the guest uses: install kmod (scripts/install-deps.sh)"
fi
command -v ip >/dev/null || [ ${#vcans[@]} -eq 0 ] || die "ip (iproute2) not found: the guest needs it to create ${vcans[*]}"
command -v timeout >/dev/null || die "timeout (coreutils) not found"

# The run directory holds the init script and is named on the kernel command line, which
# cannot quote: if $TMPDIR has a space or a comma, use /tmp.
tmp_base=${TMPDIR:-/tmp}
[[ "$tmp_base" =~ ^[^[:space:],]+$ ]] || tmp_base=/tmp
work=$(mktemp -d "$tmp_base/hesa-uml.XXXXXX")
[ -n "${HESA_UML_KEEP:-}" ] || trap 'rm -rf "$work"' EXIT
chmod 755 "$work"
mkdir "$work/out"
scratch=/dev/hesa-guest

# The guest's init: bash from the host root (read-only).
{
  echo '#!/bin/bash'
  echo "scratch=$scratch"
  printf 'out=%q\n' "$work/out"
  cat <<'INIT'
export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
halt() { sync; /bin/systemctl poweroff -ff >/dev/null 2>&1; echo o > /proc/sysrq-trigger; sleep 5; }
mount -t proc proc /proc && mount -t sysfs sysfs /sys
mountpoint -q /dev || mount -t devtmpfs devtmpfs /dev
mkdir -p "$scratch" /dev/shm && mount -t tmpfs -o mode=755 tmpfs "$scratch" &&
  mount -t tmpfs -o mode=1777 tmpfs /dev/shm
# The host's run directory, read-write, at its own path (a mount point that hides nothing else).
mount -t hostfs -o "$out" none "$out" || { echo "cannot mount the host result dir" >&2; halt; }
fail() { echo "$*" > "$out/guest-error"; halt; }
[ -d "$scratch" ] && [ -w "$scratch" ] || fail "cannot mount a tmpfs at $scratch"
mkdir -p "$scratch/tmp" "$scratch/home" "$scratch/modroot/lib" && chmod 1777 "$scratch/tmp" &&
  ln -s /usr/lib/uml/modules "$scratch/modroot/lib/modules" || fail "cannot prepare $scratch"
export TMPDIR=$scratch/tmp HOME=$scratch/home HESA_GUEST_MODROOT=$scratch/modroot
# No network device but loopback: UML gets one only from an eth= option, which is never given.
for dev in /sys/class/net/*; do
  name=${dev##*/}
  [ "$name" = lo ] || fail "the guest has a network device '$name'; refusing to run (no packet may leave this machine)"
done
ip link set up lo 2>/dev/null
INIT
  for m in "${modules[@]}"; do
    printf 'modprobe -d "$HESA_GUEST_MODROOT" %q 2>"$out/modprobe.err" || fail "modprobe %q failed: $(cat "$out/modprobe.err") (modules of $(uname -r) in /usr/lib/uml/modules)"\n' "$m" "$m"
  done
  for v in "${vcans[@]}"; do
    printf 'ip link add dev %q type vcan 2>"$out/ip.err" && ip link set up %q 2>>"$out/ip.err" || fail "creating vcan %q failed: $(cat "$out/ip.err")"\n' "$v" "$v" "$v"
  done
  for s in "${setups[@]}"; do
    printf '( %s ) >"$out/setup.log" 2>&1 || fail "setup command failed: %q: $(tail -5 "$out/setup.log")"\n' "$s" "$s"
  done
  for name in "${envs[@]}"; do
    [ -n "${!name+x}" ] && printf 'export %s=%q\n' "$name" "${!name}"
  done
  while IFS='=' read -r name _; do
    case "$name" in HESA_*|GTEST_*) printf 'export %s=%q\n' "$name" "${!name}" ;; esac
  done < <(env)
  printf 'cd %q || fail "cannot cd to %q in the guest"\n' "$PWD" "$PWD"
  printf '%q ' "$@"
  echo '>"$out/stdout" 2>"$out/stderr"'
  echo 'echo $? > "$out/rc"'
  echo 'halt'
} > "$work/init"
chmod 755 "$work/init"

set +e
timeout --kill-after=10 "$timeout_s" "$kernel" mem="$mem" rootfstype=hostfs rootflags=/ ro \
  init="$work/init" umid="hesa$$" uml_dir="$work/" con0=null,fd:2 con=null quiet \
  </dev/null >"$work/console.log" 2>&1
uml_rc=$?
set -e

if [ -f "$work/out/guest-error" ]; then
  die "guest set-up: $(cat "$work/out/guest-error")"
fi
if [ ! -f "$work/out/rc" ]; then
  reason="the guest did not finish"
  [ $uml_rc -eq 124 ] && reason="the guest did not finish within ${timeout_s} s (timeout)"
  echo "run-in-uml: FAIL: $reason (kernel $kernel, exit $uml_rc). Last console lines:" >&2
  tail -n 25 "$work/console.log" >&2
  exit 1
fi
cat "$work/out/stdout"
cat "$work/out/stderr" >&2
rc=$(cat "$work/out/rc")
[[ "$rc" =~ ^[0-9]+$ ]] || die "unreadable exit code '$rc' from the guest"
exit "$rc"
