#!/bin/bash
# S33: hesa run --record DIR (simulated hardware, 20 s: calibration, sign check, walking), then
# hesa replay of DIR/raw.csv with DIR/ticks.csv: the torque columns match the run's own
# replay-out rows exactly (text compare of the shortest round-trip decimals), and are not all 0.
set -euo pipefail
: "${HESA:?}" "${HESA_SOURCE_DIR:?}"
cd "$HESA_SOURCE_DIR"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# This shared VM overruns now and then; the default S11 limits (2 consecutive, 0.1 % in 1 s)
# would then latch deadline_overrun and the run would never assist: loosened to the schema's
# maxima here, since this test is about replay, not S11 (S37: with an engineering override).
sed -e 's|overrun_consecutive_limit: 2 |overrun_consecutive_limit: 10 |' \
    -e 's|overrun_share_limit: 0.001 |overrun_share_limit: 0.1 |' \
    -e 's|^  rejected_frames_limit_per_s: 10 .*|&\n  engineering_override: "replay test on a shared VM: S11 loosened"|' \
    config/hesa.yaml >"$tmp/hesa.yaml"
grep -q "overrun_share_limit: 0.1 " "$tmp/hesa.yaml" || { echo "FAIL: could not loosen S11"; exit 1; }
"$HESA" run --config "$tmp/hesa.yaml" --duration 20 --domain 152 --record "$tmp/rec" >"$tmp/run.out" 2>&1
cat "$tmp/run.out"
ls -l "$tmp/rec"
"$HESA" replay --config "$tmp/hesa.yaml" --input "$tmp/rec/raw.csv" --ticks "$tmp/rec/ticks.csv" \
  --output "$tmp/replay.csv" --quiet
cols() { grep -v '^#' "$1" | cut -d, -f1,2,10,17; }
cols "$tmp/rec/replay_out.csv" >"$tmp/a"
cols "$tmp/replay.csv" >"$tmp/b"
echo "recorded rows $(wc -l <"$tmp/a"), replayed rows $(wc -l <"$tmp/b")"
[ "$(wc -l <"$tmp/a")" -gt 9000 ] || { echo "FAIL: recording too short"; exit 1; }
nonzero=$(awk -F, 'NR > 1 && ($3 + 0 != 0 || $4 + 0 != 0)' "$tmp/a" | wc -l)
echo "rows with non-zero torque: $nonzero"
# (on this branch the default simulation stops at the S10 sign check: ±1 Nm for 0.2 s)
[ "$nonzero" -gt 50 ] || { echo "FAIL: no torque was commanded: nothing to compare"; exit 1; }
diff "$tmp/a" "$tmp/b" >/dev/null || { echo "FAIL: replay differs"; diff "$tmp/a" "$tmp/b" | head; exit 1; }
echo PASS
