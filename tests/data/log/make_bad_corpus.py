#!/usr/bin/env python3
"""Writes the malformed-file corpus tests/data/log/bad/ and its table bad/EXPECTED.tsv
(file, expected line, expected column (0 = whole line), message fragment). Every file must be
refused with exactly that line and column and a message containing the fragment
(tests/unit/log/test_bad_corpus.cpp). Re-run after editing: python3 make_bad_corpus.py"""
import os

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "bad")
HDR = "t_ns,device,seq,a1x,a1y,a1z,g1x,g1y,g1z,temp1,a2x,a2y,a2z,g2x,g2y,g2z,temp2"
RAW_PRE = "# hesa raw-log v1\n# units: raw\n# accel_range_g: 4\n# gyro_range_dps: 500\n" + HDR + "\n"
SI_PRE = "# hesa raw-log v1\n# units: si\n" + HDR + "\n"
R1 = "1000000,torso,1,10,-8190,300,-5,7,12,-1500,11,8191,-301,-4,-6,-13,-1490\n"
R2 = "3000000,thigh_left,1,0,8192,0,1,2,3,-1400,,,,,,,\n"
S1 = "0,thigh_left,0,-1.66,-10.18,0.04,1.184642,-1.542435,-0.443968,,,,,,,,\n"
IMU_PRE = "# hesa imu-csv v1\nt_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\n"
I1 = "0,0.01,-0.02,0.03,0.1,0.2,9.8\n"
I2 = "0.0035,0.01,-0.02,0.03,0.1,0.2,9.8\n"
TRUTH_PRE = "# optical ground truth\nt_s,q_w,q_x,q_y,q_z,movement\n"
REPLAY_HDR = ("t_ns,mode,faults,left_hip_flexion_deg,left_hip_adduction_deg,"
              "left_hip_internal_rotation_deg,left_hip_flexion_velocity_deg_s,left_gait_phase,"
              "left_walking,left_torque_command_nm,right_hip_flexion_deg,right_hip_adduction_deg,"
              "right_hip_internal_rotation_deg,right_hip_flexion_velocity_deg_s,right_gait_phase,"
              "right_walking,right_torque_command_nm")
REPLAY_PRE = "# hesa replay-out v1\n" + REPLAY_HDR + "\n"
P1 = "1000000,standby,,10.5,1,-2,30,,0,0,,,,,,,\n"
ORIENT_PRE = "t_s,q_w,q_x,q_y,q_z\n"

cases = []  # (name, bytes, line, column, fragment)


def case(name, text, line, column, fragment):
    data = text.encode() if isinstance(text, str) else text
    cases.append((name, data, line, column, fragment))


# --- raw-log v1 ----------------------------------------------------------------------------
case("raw_truncated_row.csv", RAW_PRE + R1 + "2000000,torso,2,10,-8190,300,-5,7,12,-1500\n",
     7, 11, "truncated row")
case("raw_extra_column.csv", RAW_PRE + R1 + R2.replace(",,,,,,,\n", ",,,,,,,,\n"), 7, 18,
     "extra column")
case("raw_non_numeric_cell.csv", RAW_PRE + R1.replace(",-8190,", ",abc,", 1), 6, 5,
     "'abc' is not an integer")
case("raw_wrong_device_name.csv", RAW_PRE + R1 + R2.replace("thigh_left", "thigh_middle"), 7, 2,
     "unknown device 'thigh_middle'")
case("raw_backwards_time.csv", RAW_PRE + R2 + R1, 7, 1, "backwards time")
# One corrupt time stamp (t_ns + 9e18): refused at its row, never ticked through.
case("raw_corrupt_time_jump.csv", RAW_PRE + R1 + R2.replace("3000000,", "9000000000003000000,", 1),
     7, 1, "time jump")
case("raw_header_missing.csv",
     "# hesa raw-log v1\n# units: raw\n# accel_range_g: 4\n# gyro_range_dps: 500\n" + R1, 5, 1,
     "header line seems to be missing")
case("raw_magic_missing.csv", RAW_PRE.replace("# hesa raw-log v1\n", "") + R1, 1, 0,
     "expected the magic comment '# hesa raw-log v1'")
case("raw_magic_wrong_version.csv", RAW_PRE.replace("v1", "v2") + R1, 1, 0,
     "expected the magic comment")
case("raw_units_missing.csv", RAW_PRE.replace("# units: raw\n", "") + R1, 4, 0,
     "missing metadata '# units: raw' or '# units: si'")
case("raw_units_unknown.csv", RAW_PRE.replace("units: raw", "units: counts") + R1, 2, 0,
     "unknown units 'counts'")
case("raw_ranges_missing.csv", RAW_PRE.replace("# accel_range_g: 4\n", "") + R1, 4, 0,
     "missing metadata '# accel_range_g: N'")
case("raw_accel_range_invalid.csv", RAW_PRE.replace("accel_range_g: 4", "accel_range_g: 3") + R1,
     3, 0, "'accel_range_g: 3' is not a valid range; expected one of 2, 4, 8, 16")
case("raw_gyro_range_invalid.csv",
     RAW_PRE.replace("gyro_range_dps: 500", "gyro_range_dps: 300") + R1, 4, 0,
     "'gyro_range_dps: 300' is not a valid range; expected one of 250, 500, 1000, 2000")
case("raw_int16_overflow.csv", RAW_PRE + R1.replace(",12,-1500,", ",32768,-1500,", 1), 6, 9,
     "outside the int16 register range [-32768, 32767]")
case("raw_int16_underflow.csv", RAW_PRE + R1.replace(",-1500,", ",-32769,", 1), 6, 10,
     "outside the int16 register range")
case("raw_decimal_in_raw_units.csv", RAW_PRE + R1.replace(",300,", ",300.5,", 1), 6, 6,
     "'300.5' is not an integer")
case("raw_seq_overflow.csv", RAW_PRE + R1.replace(",torso,1,", ",torso,65536,", 1), 6, 3,
     "outside the uint16 seq range [0, 65535]")
case("raw_seq_negative.csv", RAW_PRE + R1.replace(",torso,1,", ",torso,-1,", 1), 6, 3,
     "outside the uint16 seq range")
case("raw_chip2_partly_empty.csv", RAW_PRE + R1.replace(",8191,", ",,", 1), 6, 12,
     "chip-2 columns (a2x..temp2) must be all empty")
case("raw_chip2_first_empty.csv", RAW_PRE + R1.replace(",-1500,11,", ",-1500,,", 1), 6, 12,
     "filled cell while a2x is empty")
case("raw_crlf_line_ends.csv", (RAW_PRE + R1).replace("\n", "\r\n"), 1, 0, "CRLF line end")
case("raw_unterminated_last_line.csv", RAW_PRE + R1 + R2.rstrip("\n"), 7, 0,
     "last line has no '\\n' line end")
case("raw_empty_file.csv", "", 0, 0, "empty file")
case("raw_no_header_line.csv", RAW_PRE.replace(HDR + "\n", ""), 4, 0, "missing header line")
case("raw_blank_line.csv", RAW_PRE + R1 + "\n" + R2, 7, 0, "empty line")
case("raw_si_nan.csv", SI_PRE + S1.replace(",-1.66,", ",nan,", 1), 4, 4, "'nan' is not finite")
case("raw_si_inf.csv", SI_PRE + S1.replace(",1.184642,", ",-inf,", 1), 4, 7, "'-inf' is not finite")
case("raw_si_out_of_double_range.csv", SI_PRE + S1.replace(",0.04,", ",1e400,", 1), 4, 6,
     "outside the range of a double")
case("raw_t_ns_not_integer.csv", RAW_PRE + R1.replace("1000000,", "1.5e6,", 1), 6, 1,
     "'1.5e6' is not an integer")
case("raw_t_ns_overflow.csv", RAW_PRE + R1.replace("1000000,", "99999999999999999999,", 1), 6, 1,
     "outside the int64 range")
case("raw_wrong_column_name.csv", RAW_PRE.replace(",a1x,", ",ax1,") + R1, 5, 4,
     "expected 'a1x'")
case("raw_columns_reordered.csv", RAW_PRE.replace("t_ns,device,", "device,t_ns,") + R1, 5, 1,
     "expected 't_ns'")
case("raw_header_too_short.csv", RAW_PRE.replace(",temp2", "") + R1, 5, 17,
     "has only 16 columns")
case("raw_duplicate_metadata.csv", RAW_PRE.replace("# units: raw\n", "# units: raw\n# units: si\n")
     + R1, 3, 0, "duplicate metadata key 'units'")
case("raw_utf8_bom.csv", b"\xef\xbb\xbf" + (RAW_PRE + R1).encode(), 1, 0, "byte-order mark")
case("raw_nul_byte.csv", (RAW_PRE + R1).encode().replace(b",-5,", b",-\x005,", 1), 6, 0,
     "NUL byte")
case("raw_carriage_return_in_metadata.csv",
     RAW_PRE.replace("# gyro_range_dps: 500\n", "# gyro_range_dps: 500\n# note: a\rb\n") + R1, 5, 0,
     "carriage return")
case("raw_space_in_cell.csv", RAW_PRE + R1.replace(",-5,", ", -5,", 1), 6, 7,
     "' -5' is not an integer")
case("raw_plus_sign.csv", RAW_PRE + R1.replace(",300,", ",+300,", 1), 6, 6,
     "'+300' is not an integer")
case("raw_empty_chip1_cell.csv", RAW_PRE + R1.replace(",300,", ",,", 1), 6, 6,
     "empty cell; expected an integer")
case("raw_si_empty_accel.csv", SI_PRE + S1.replace(",-10.18,", ",,", 1), 4, 5,
     "empty cell; expected a decimal number")
case("raw_empty_device.csv", RAW_PRE + R1.replace(",torso,", ",,", 1), 6, 2, "unknown device ''")
case("raw_device_name_case.csv", RAW_PRE + R1.replace(",torso,", ",Torso,", 1), 6, 2,
     "expected torso, thigh_left or thigh_right")
case("raw_duplicate_extra_column.csv", RAW_PRE.replace(",temp2\n", ",temp2,seq\n") +
     R1.replace("\n", ",0\n"), 5, 18, "duplicate column name 'seq'")
case("raw_overlong_line.csv", RAW_PRE + "1" * 70000 + "\n", 6, 0, "line longer than 65536 bytes")
case("raw_imu_csv_given.csv", IMU_PRE + I1, 1, 0, "is this a raw-log v1 file?")
case("raw_comment_before_magic.csv", "# note\n" + RAW_PRE + R1, 1, 0, "expected the magic comment")

# --- imu-csv v1 ----------------------------------------------------------------------------
case("imu_magic_missing.csv", IMU_PRE.replace("# hesa imu-csv v1\n", "") + I1, 1, 0,
     "expected the magic comment '# hesa imu-csv v1'")
case("imu_header_missing.csv", "# hesa imu-csv v1\n" + I1, 2, 1,
     "header line seems to be missing")
case("imu_truncated_row.csv", IMU_PRE + I1 + "0.0035,0.01,-0.02\n", 4, 4, "truncated row")
case("imu_extra_column.csv", IMU_PRE + I1 + I2.replace("\n", ",1\n"), 4, 8, "extra column")
case("imu_non_numeric_cell.csv", IMU_PRE + I1.replace(",0.2,", ",0.2x,"), 3, 6,
     "'0.2x' is not a number")
case("imu_backwards_time.csv", IMU_PRE + I2 + I1, 4, 1, "backwards time")
case("imu_nan.csv", IMU_PRE + I1.replace(",9.8", ",nan"), 3, 7, "not finite")
case("imu_raw_log_given.csv", RAW_PRE + R1, 1, 0, "is this a imu-csv v1 file?")
case("imu_crlf_line_ends.csv", (IMU_PRE + I1).replace("\n", "\r\n"), 1, 0, "CRLF line end")

# --- BROAD truth ---------------------------------------------------------------------------
case("truth_partial_nan.csv", TRUTH_PRE + "0,1,0,0,0,0\n0.0035,nan,0,0,0,1\n", 4, 2,
     "quaternion partly NaN")
case("truth_movement_not_flag.csv", TRUTH_PRE + "0,1,0,0,0,2\n", 3, 6,
     "outside the movement flag range [0, 1]")
case("truth_infinite.csv", TRUTH_PRE + "0,inf,0,0,0,0\n", 3, 2, "is infinite")
case("truth_header_missing.csv", "# optical ground truth\n0,1,0,0,0,0\n", 2, 1,
     "header line seems to be missing")

# --- orientation output ----------------------------------------------------------------------
case("orient_nan.csv", ORIENT_PRE + "0,nan,0,0,0\n", 2, 2, "not finite")
case("orient_wrong_header.csv", "t_s,qw,qx,qy,qz\n0,1,0,0,0\n", 1, 2, "expected 'q_w'")

# --- replay-out v1 -------------------------------------------------------------------------
case("replay_unknown_mode.csv", REPLAY_PRE + P1.replace("standby", "walking"), 3, 2,
     "unknown mode 'walking'")
case("replay_unknown_fault.csv", REPLAY_PRE + P1.replace(",standby,,", ",fault,imu_stale|oops,"),
     3, 3, "unknown fault name 'oops'")
case("replay_duplicate_fault.csv",
     REPLAY_PRE + P1.replace(",standby,,", ",fault,imu_stale|imu_stale,"), 3, 3, "listed twice")
case("replay_phase_not_walking.csv", REPLAY_PRE + P1.replace(",30,,0,", ",30,0.5,0,"), 3, 8,
     "gait phase given while walking is 0")
case("replay_phase_out_of_range.csv", REPLAY_PRE + P1.replace(",30,,0,", ",30,1,1,"), 3, 8,
     "outside [0, 1)")
case("replay_partial_angles.csv", REPLAY_PRE + P1.replace(",10.5,1,", ",10.5,,"), 3, 5,
     "empty angle cell")
case("replay_backwards_time.csv", REPLAY_PRE + P1 + P1.replace("1000000,", "999999,", 1), 4, 1,
     "backwards time")
case("replay_truncated_row.csv", REPLAY_PRE + "1000000,standby,,10.5,1\n", 3, 6,
     "truncated row")
case("replay_magic_missing.csv", REPLAY_HDR + "\n" + P1, 1, 0, "expected the magic comment")

os.makedirs(HERE, exist_ok=True)
for f in os.listdir(HERE):
    os.remove(os.path.join(HERE, f))
with open(os.path.join(HERE, "EXPECTED.tsv"), "w") as table:
    table.write("# file\tline\tcolumn\tmessage fragment (generated by ../make_bad_corpus.py)\n")
    for name, data, line, column, fragment in cases:
        with open(os.path.join(HERE, name), "wb") as f:
            f.write(data)
        table.write(f"{name}\t{line}\t{column}\t{fragment}\n")
with open(os.path.join(HERE, ".gitattributes"), "w") as f:
    f.write("# byte-exact: CRLF, BOM and NUL cases must stay as written\n* -text -diff\n")
print(f"{len(cases)} files")
