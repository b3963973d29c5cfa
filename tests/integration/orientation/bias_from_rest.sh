#!/usr/bin/env bash
# `hesa orientation --bias-from-rest S` and `--bias X,Y,Z` on generated imu-csv files with a
# known gyro bias: the filter starts from the mean gyro of a resting start (to the noise), a
# start that moves is refused, and so are a bias outside the filter's range and both options.
#   bias_from_rest.sh HESA
set -u
hesa=${1:?usage: bias_from_rest.sh HESA}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# 8 s at 200 Hz, gravity on z, gyro = bias + a zero-mean +-0.001 rad/s alternating noise.
# $1: file, $2: 1 if the device turns about x at 0.5 rad/s during the first 2 s.
generate() {
  awk -v turn="$2" 'BEGIN {
    print "# hesa imu-csv v1"; print "t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2"
    bx = 0.030; by = -0.020; bz = 0.040
    for (i = 0; i < 1600; i++) {
      t = i / 200.0; n = (i % 2 == 0) ? 0.001 : -0.001
      w = (turn == 1 && t < 2.0) ? 0.5 * sin(3.14159265 * t) : 0.0
      printf "%.4f,%.6f,%.6f,%.6f,0,0,9.81\n", t, bx + n + w, by - n, bz + n
    }
  }' > "$1"
}
# The bias columns (6-8) of the first output row.
first_bias() { grep -v '^#' "$1" | sed -n 2p | cut -d, -f6-8; }

generate "$dir/rest.csv" 0
generate "$dir/moving.csv" 1

# Without a starting bias the filter starts from zero.
"$hesa" orientation --input "$dir/rest.csv" --output "$dir/none.csv" >/dev/null ||
  fail "plain run failed"
none=$(first_bias "$dir/none.csv")

out=$("$hesa" orientation --input "$dir/rest.csv" --output "$dir/rest_out.csv" \
      --bias-from-rest 2 2>&1) || fail "--bias-from-rest on a resting start failed: $out"
echo "$out"
[[ $out == *"gyro bias from the first 2 s at rest"* ]] || fail "no bias line printed"
got=$(first_bias "$dir/rest_out.csv")
echo "first row bias without: $none, with --bias-from-rest 2: $got"
awk -F, -v g="$got" 'BEGIN {
  split(g, b, ","); e[1] = 0.030; e[2] = -0.020; e[3] = 0.040
  for (k = 1; k <= 3; k++) { d = b[k] - e[k]; if (d < 0) d = -d; if (d > 2e-4) exit 1 }
}' || fail "bias from rest $got is not the generated 0.030,-0.020,0.040 rad/s (to 2e-4)"
[ "$none" != "$got" ] || fail "--bias-from-rest changed nothing"

# --bias X,Y,Z: exactly that bias in the first row (the output has 6+ digits).
"$hesa" orientation --input "$dir/rest.csv" --output "$dir/given.csv" \
  --bias 0.03,-0.02,0.04 >/dev/null || fail "--bias failed"
given=$(first_bias "$dir/given.csv")
awk -v g="$given" 'BEGIN { split(g, b, ","); if (b[1] != 0.03 || b[2] != -0.02 || b[3] != 0.04) exit 1 }' ||
  fail "--bias 0.03,-0.02,0.04 gave a first-row bias of $given"

# A start that moves is refused (exit 1) with the reason, and writes no output.
out=$("$hesa" orientation --input "$dir/moving.csv" --output "$dir/moving_out.csv" \
      --bias-from-rest 2 2>&1); rc=$?
echo "$out"
[ $rc -eq 1 ] || fail "a moving start exited $rc, not 1"
[[ $out == *"not at rest in that window"* ]] || fail "a moving start: no reason given"
[ ! -e "$dir/moving_out.csv" ] || fail "a refused run wrote its output"

# A bias outside the filter's range (degrees given as rad/s, say) is refused.
out=$("$hesa" orientation --input "$dir/rest.csv" --output "$dir/big.csv" --bias 2,0,0 2>&1); rc=$?
[ $rc -eq 1 ] && [[ $out == *"rest_gyro_bias_max_rad_s"* ]] ||
  fail "--bias 2,0,0 exited $rc: $out"
# Both options at once: a usage error.
"$hesa" orientation --input "$dir/rest.csv" --output "$dir/both.csv" --bias-from-rest 2 \
  --bias 0,0,0 >/dev/null 2>&1; rc=$?
[ $rc -eq 2 ] || fail "--bias-from-rest with --bias exited $rc, not 2"
echo "PASS"
