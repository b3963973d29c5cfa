#!/bin/bash
# The packaged systemd unit is accepted by systemd-analyze verify and never restarts the
# controller (S14), and the check refuses units that would: Restart=on-failure (a fault exit),
# Restart=always, a later Restart= overriding Restart=no, RestartForceExitStatus=, a warning of
# systemd's parser (an unknown Restart= value), no real-time limits.
set -uo pipefail
: "${HESA_SOURCE_DIR:?}"
check="$HESA_SOURCE_DIR/packaging/check-service-unit.sh"
unit="$HESA_SOURCE_DIR/packaging/hesa.service"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
bash "$check" "$unit" || { echo "FAIL: the packaged unit is refused"; exit 1; }

refused() {  # NAME SED-SCRIPT EXPECTED-MESSAGE
  sed "$2" "$unit" > "$tmp/$1.service"
  cmp -s "$unit" "$tmp/$1.service" && { echo "FAIL: $1: the edit changed nothing"; exit 1; }
  if bash "$check" "$tmp/$1.service" > "$tmp/out" 2>&1; then
    cat "$tmp/out"; echo "FAIL: $1: accepted"; exit 1
  fi
  grep -q -- "$3" "$tmp/out" || { cat "$tmp/out"; echo "FAIL: $1: message"; exit 1; }
  echo "refused as expected: $1: $(head -n 1 "$tmp/out")"
}
refused on-failure 's/^Restart=no/Restart=on-failure/' "Restart=on-failure: must be Restart=no (S14"
refused always 's/^Restart=no/Restart=always/' "Restart=always: must be Restart=no"
refused override '/^Restart=no/a Restart=on-abnormal' "Restart=on-abnormal: must be Restart=no"
refused force-exit '/^Restart=no/a RestartForceExitStatus=1' "RestartForceExitStatus=1 restarts"
refused parser-warning 's/^Restart=no/Restart=no\nTimeoutStopSec=soon/' "systemd-analyze verify: .*Failed to parse time value"
refused no-rtprio '/^LimitRTPRIO=/d' "LimitRTPRIO=<unset>"
refused no-memlock 's/^LimitMEMLOCK=.*/LimitMEMLOCK=64K/' "LimitMEMLOCK= must be infinity"
echo PASS
