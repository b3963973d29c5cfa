#!/usr/bin/env python3
"""Writes the malformed device files of this folder and EXPECTED.txt.

Each case is config/hesa.yaml (or a small text) with one defect. The line number in
EXPECTED.txt is computed here, from where the defect was put, not from what the loader says;
the fragment is the part of the message the loader must produce (tests/unit/config/
test_config_corpus.cpp, S34_bad_config_corpus_is_refused). Re-run after changing
config/hesa.yaml:  python3 tests/data/config/bad/generate.py
"""
import os
import re

HERE = os.path.dirname(os.path.abspath(__file__))
BASE = open(os.path.join(HERE, "..", "..", "..", "..", "config", "hesa.yaml"), encoding="utf-8").read()
LINES = BASE.split("\n")

cases = []  # (name, bytes, line or None, fragment)


def line_of(key, after=None):
    """1-based line of the first `key:` (after the line of `after:` when given)."""
    start = 0
    if after is not None:
        start = line_of(after) if isinstance(after, str) else after
    for i in range(start, len(LINES)):
        if re.match(r"^\s*" + re.escape(key) + r":", LINES[i]):
            return i + 1
    raise KeyError(key)


def set_value(key, value, after=None):
    """The base text with `key`'s value replaced (comment dropped); returns (text, line)."""
    n = line_of(key, after)
    lines = list(LINES)
    indent = re.match(r"^(\s*)", lines[n - 1]).group(1)
    lines[n - 1] = f"{indent}{key}: {value}"
    return "\n".join(lines), n


def delete_key(key, after=None):
    n = line_of(key, after)
    lines = list(LINES)
    del lines[n - 1]
    return "\n".join(lines), n


def insert_after(key, new_line, after=None):
    """Inserts new_line (same indent as key) below key; returns (text, line of new_line)."""
    n = line_of(key, after)
    lines = list(LINES)
    indent = re.match(r"^(\s*)", lines[n - 1]).group(1)
    lines.insert(n, indent + new_line)
    return "\n".join(lines), n + 1


def add(name, text, line, fragment):
    data = text.encode("utf-8") if isinstance(text, str) else text
    cases.append((name, data, line, fragment))


def add_value(name, key, value, fragment, after=None):
    text, n = set_value(key, value, after)
    add(name, text, n, fragment)


# --- bytes and documents
add("empty_file.yaml", "", None, "file is empty (0 bytes)")
add("only_comments.yaml", "# a device file with nothing in it\n\n   \n", None,
    "file is empty (only comments or blank lines)")
t, n = set_value("mass_kg", "75.0")
lines = t.split("\n")
add("binary_nul_byte.yaml", ("\n".join(lines[:n - 1]) + "\n  mass_kg: 7\x005.0\n" +
                            "\n".join(lines[n:])).encode("utf-8"), n, "binary file: NUL byte")
add("invalid_utf8.yaml", BASE.encode("utf-8").replace(b"# body mass", b"# body \xff\xfe mass"),
    line_of("mass_kg"), "invalid UTF-8 (byte 0xFF)")
add("control_character.yaml", BASE.replace("height_m: 1.75", "height_m: 1.75\x07"),
    line_of("height_m"), "control character 0x07")
add("tab_indentation.yaml", BASE.replace("  mass_kg: 75.0", "\tmass_kg: 75.0"),
    line_of("mass_kg"), "tab in the indentation")
add("two_documents.yaml", BASE + "---\nhesa_config_version: 1\n", len(LINES),
    "more than one YAML document")
add("syntax_unclosed_bracket.yaml", BASE.replace("[180, 0, 0]  # chip 2", "[180, 0, 0  # chip 2"),
    None, "YAML syntax error")
add("top_level_sequence.yaml", "- torso\n- thigh_left\n", 1,
    "the top level must be a map of sections, found a sequence")
add("top_level_scalar.yaml", "hesa\n", 1, "the top level must be a map of sections, found 'hesa'")
add("deep_nesting.yaml", BASE + "extra: " + "[" * 40 + "]" * 40 + "\n", len(LINES),
    "nesting deeper than 16 levels")
add("non_scalar_key.yaml", "hesa_config_version: 1\n? [torso, thigh_left]\n: 1\n", 2,
    "a key must be a plain word")

# --- plain YAML only
add_value("anchor.yaml", "torque_max_nm", "&limit 12.0", "YAML anchors (&limit) are not allowed")
t, n = insert_after("torque_max_nm", "<<: {ramp_time_s: 0.5}")
add("merge_key.yaml", t, n, "safety.<<: YAML merge keys (<<) are not allowed")
add_value("explicit_tag.yaml", "torque_max_nm", "!!float 12", "explicit YAML tags")
t = BASE.replace("torque_max_nm: 12.0 ", "torque_max_nm: &t 12.0 ").replace(
    "sign_check_torque_nm: 1.0 ", "sign_check_torque_nm: *t ")
add("anchor_and_alias.yaml", t, line_of("torque_max_nm"), "YAML anchors (&t) are not allowed")

# --- keys
t, n = set_value("torque_max_nm", "12.0")
add("unknown_key_typo.yaml", t.replace("torque_max_nm: 12.0", "torque_max_n: 12.0"), n,
    "safety.torque_max_n: unknown key; did you mean 'torque_max_nm'?")
add("unknown_section_typo.yaml", BASE.replace("\ntelemetry:", "\ntelemetri:"), line_of("telemetry"),
    "telemetri: unknown key; did you mean 'telemetry'?")
t, n = insert_after("mass_kg", "torque_max_nm: 12.0")
add("key_in_wrong_section.yaml", t, n,
    "wearer.torque_max_nm: unknown key; that key belongs at 'safety.torque_max_nm'")
t, n = insert_after("accel_range_g", "gyro_range_deg_s: 500", after="torso")
add("unknown_device_key.yaml", t, n,
    "devices.torso.gyro_range_deg_s: unknown key; did you mean 'gyro_range_dps'?")
add("unknown_device_name.yaml", BASE.replace("  thigh_right:", "  thigh_middle:"),
    line_of("thigh_right"), "devices.thigh_middle: unknown key")
t, n = insert_after("torque_max_nm", "torque_max_nm: 10.0")
add("duplicate_safety_key.yaml", t, n,
    f"safety.torque_max_nm: duplicate key (first given on line {line_of('torque_max_nm')})")
lines = list(LINES)
torso = line_of("torso")
block = lines[torso - 1:torso + 5]
lines[torso + 5:torso + 5] = block
add("duplicate_device.yaml", "\n".join(lines), torso + 6,
    f"devices.torso: duplicate key (first given on line {torso})")
add("duplicate_top_section.yaml", BASE + "wearer:\n  mass_kg: 80.0\n  height_m: 1.8\n",
    len(LINES), f"wearer: duplicate key (first given on line {line_of('wearer')})")

# --- missing
for key in ("torque_max_nm", "stream_timeout_s", "trunk_tilt_limit_deg",
            "measured_torque_ticks"):
    t, _ = delete_key(key)
    add(f"missing_safety_{key}.yaml", t, line_of("torque_max_nm") if key != "torque_max_nm"
        else line_of("measured_torque_factor") - 1,
        f"safety.{key}: missing required key (a safety key, SAFETY.md: no default)")
lines = list(LINES)
s0 = line_of("safety")
s1 = line_of("actuators")
del lines[s0 - 1:s1 - 2]
add("missing_safety_section.yaml", "\n".join(lines), line_of("hesa_config_version"),
    "safety: missing required section")
t, _ = delete_key("hesa_config_version")
add("missing_version.yaml", t, None, "hesa_config_version: missing required key")
t, _ = delete_key("can_node_id", after="left_hip")
add("missing_actuator_node_id.yaml", t, line_of("protocol", after="left_hip"),
    "actuators.left_hip.can_node_id: missing required key")
t, _ = delete_key("direction", after="right_hip")
add("missing_actuator_direction.yaml", t, line_of("protocol", after="right_hip"),
    "actuators.right_hip.direction: missing required key")
t, _ = delete_key("mass_kg")
add("missing_wearer_mass.yaml", t, line_of("height_m") - 1, "wearer.mass_kg: missing required key")

# --- types
add_value("version_2.yaml", "hesa_config_version", "2",
          "hesa_config_version: value 2 is out of range; allowed: integer in [1, 1]")
t, n = set_value("hesa_config_version", "2")
add("version_2_with_new_keys.yaml", t.replace("\nwearer:", "\nwearer_v2:"), n,
    "hesa_config_version: value 2 is out of range; allowed: integer in [1, 1]")
t, _ = delete_key("hesa_config_version")
add("missing_version_with_unknown_key.yaml", t.replace("\nwearer:", "\nwearer_v2:"), None,
    "hesa_config_version: missing required key")
add_value("version_quoted.yaml", "hesa_config_version", '"1"',
          'expected an integer (unquoted), found the string "1"')
add_value("string_for_real.yaml", "torque_max_nm", "twelve",
          "safety.torque_max_nm: expected a real number, found 'twelve'; allowed: real in [0, 60] Nm")
add_value("quoted_real.yaml", "torque_max_nm", '"12"',
          'safety.torque_max_nm: expected a number (unquoted), found the string "12"')
add_value("map_for_real.yaml", "torque_max_nm", "{value: 12}",
          "safety.torque_max_nm: expected a real number, found a map")
add_value("sequence_for_real.yaml", "ramp_time_s", "[0.5, 1.0]",
          "safety.ramp_time_s: expected a real number, found a sequence")
add_value("null_for_real.yaml", "torque_max_nm", "",
          "safety.torque_max_nm: expected a real number, found no value")
add_value("tilde_for_real.yaml", "hip_speed_limit_deg_s", "~",
          "safety.hip_speed_limit_deg_s: expected a real number, found no value")
add_value("number_with_unit.yaml", "torque_max_nm", "12 Nm",
          "safety.torque_max_nm: expected a real number, found '12 Nm'")
t, n = set_value("wearer", "heavy")
add("scalar_for_section.yaml", "\n".join(l for l in t.split("\n")
                                         if not l.startswith(("  mass_kg", "  height_m"))), n,
    "wearer: expected a section (a map of keys), found 'heavy'")
add_value("integer_with_fraction.yaml", "rate_hz", "500.5",
          "control.rate_hz: expected an integer (no fraction or exponent), found '500.5'")
add_value("integer_with_exponent.yaml", "measured_torque_ticks", "3e0",
          "safety.measured_torque_ticks: expected an integer (no fraction or exponent), found '3e0'")
add_value("integer_overflow.yaml", "can_node_id", "99999999999999999999",
          "actuators.left_hip.can_node_id: value 99999999999999999999 is out of range",
          after="left_hip")
add_value("bool_yes.yaml", "enabled", "yes",
          "telemetry.enabled: expected true or false (YAML 1.1 spellings such as yes/no/on/off/True "
          "are refused), found 'yes'", after="telemetry")
add_value("bool_capitalised.yaml", "enabled", "True",
          "recording.enabled: expected true or false", after="recording")
add_value("bool_quoted.yaml", "enabled", '"true"',
          'telemetry.enabled: expected true or false (YAML 1.1 spellings such as yes/no/on/off/True '
          'are refused), found the string "true"', after="telemetry")
add_value("bool_as_number.yaml", "enabled", "1", "telemetry.enabled: expected true or false",
          after="telemetry")
add_value("choice_typo.yaml", "source", "simulation",
          "devices.torso.source: value 'simulation' is not allowed; allowed: one of {simulated, "
          "serial, i2c}; did you mean 'simulated'?", after="torso")
add_value("choice_unknown_model.yaml", "model", "ak80_64",
          "actuators.left_hip.model: value 'ak80_64' is not allowed; allowed: one of {ak80_9, "
          "ak60_6, ak70_10, ak10_9}", after="left_hip")
add_value("choice_map.yaml", "protocol", "{name: ak_mit}",
          "actuators.left_hip.protocol: expected one of the choices, found a map", after="left_hip")
add_value("accel_range_not_allowed.yaml", "accel_range_g", "3",
          "devices.thigh_left.accel_range_g: value 3 is not allowed; allowed: one of {2, 4, 8, 16} g",
          after="thigh_left")
add_value("direction_zero.yaml", "direction", "0",
          "actuators.left_hip.direction: value 0 is not allowed; allowed: one of {-1, 1}",
          after="left_hip")
add_value("empty_string.yaml", "can_interface", '""',
          "actuators.can_interface: empty string; allowed: a non-empty string")
t, n = insert_after("chip2_rotation_xyz_deg", 'calibration_file: ""', after="torso")
add("calibration_file_empty.yaml", t, n,
    "devices.torso.calibration_file: empty string; allowed: a non-empty string")
t, n = insert_after("chip2_rotation_xyz_deg", "calibration_file: [a.yaml, b.yaml]",
                    after="thigh_left")
add("calibration_file_sequence.yaml", t, n, "devices.thigh_left.calibration_file: expected a")
add_value("triple_too_short.yaml", "chip2_rotation_xyz_deg", "[180, 0]",
          "devices.torso.chip2_rotation_xyz_deg: expected 3 values [x, y, z], found 2",
          after="torso")
add_value("triple_scalar.yaml", "chip2_rotation_xyz_deg", "180",
          "devices.thigh_right.chip2_rotation_xyz_deg: expected a sequence [x, y, z], found '180'",
          after="thigh_right")

# --- non-finite
add_value("nan.yaml", "torque_max_nm", ".nan", "safety.torque_max_nm: non-finite value '.nan'")
add_value("inf.yaml", "torque_rate_max_nm_s", ".inf",
          "safety.torque_rate_max_nm_s: non-finite value '.inf'")
add_value("negative_inf.yaml", "extension_soft_limit_deg", "-.inf",
          "safety.extension_soft_limit_deg: non-finite value '-.inf'")
add_value("nan_plain_word.yaml", "stream_timeout_s", "NaN",
          "safety.stream_timeout_s: non-finite value 'NaN'")
add_value("overflow_to_inf.yaml", "ramp_time_s", "1e999",
          "safety.ramp_time_s: non-finite value '1e999'")
add_value("triple_nan.yaml", "chip2_rotation_xyz_deg", "[180, .nan, 0]",
          "devices.torso.chip2_rotation_xyz_deg[1]: non-finite value '.nan'", after="torso")
add_value("integer_inf.yaml", "stuck_samples_limit", ".inf",
          "safety.stuck_samples_limit: non-finite value '.inf'")

# --- ranges and orderings
add_value("torque_max_too_high.yaml", "torque_max_nm", "80",
          "safety.torque_max_nm: value 80 is out of range; allowed: real in [0, 60] Nm")
add_value("torque_max_negative.yaml", "torque_max_nm", "-1",
          "safety.torque_max_nm: value -1 is out of range; allowed: real in [0, 60] Nm")
add_value("stream_timeout_too_low.yaml", "stream_timeout_s", "0.001",
          "safety.stream_timeout_s: value 0.001 is out of range; allowed: real in [0.002, 0.5] s")
add_value("stuck_samples_too_low.yaml", "stuck_samples_limit", "1",
          "safety.stuck_samples_limit: value 1 is out of range; allowed: integer in [5, 10000]")
add_value("wearer_mass_too_high.yaml", "mass_kg", "500",
          "wearer.mass_kg: value 500 is out of range; allowed: real in [30, 150] kg")
add_value("domain_id_too_high.yaml", "domain_id", "233",
          "telemetry.domain_id: value 233 is out of range; allowed: integer in [0, 232]")
add_value("rate_too_high.yaml", "rate_hz", "100000",
          "control.rate_hz: value 100000 is out of range; allowed: integer in [100, 2000] Hz")
add_value("triple_out_of_range.yaml", "chip2_rotation_xyz_deg", "[270, 0, 0]",
          "devices.torso.chip2_rotation_xyz_deg[0]: value 270 is out of range; allowed: [x, y, z], "
          "each a real in [-180, 180] deg", after="torso")
t, n = set_value("stride_period_ratio_min", "1.0")
lines = t.split("\n")
m = line_of("stride_period_ratio_max")
lines[m - 1] = "  stride_period_ratio_max: 1.0"
add("stride_min_equals_max.yaml", "\n".join(lines), n,
    "safety.stride_period_ratio_min: value 1 must be less than safety.stride_period_ratio_max = 1 "
    "(min >= max)")
add_value("temperature_derate_above_limit.yaml", "drive_temperature_derate_start_c", "90.0",
          "safety.drive_temperature_derate_start_c: value 90 must be less than "
          "safety.drive_temperature_limit_c = 80 (min >= max)")

for name in os.listdir(HERE):
    if name.endswith(".yaml"):
        os.remove(os.path.join(HERE, name))
with open(os.path.join(HERE, "EXPECTED.txt"), "w", encoding="utf-8") as manifest:
    manifest.write("# Malformed device files and what the loader must say (S34).\n"
                   "# Generated by generate.py. Columns: file | line (- when the message has none,"
                   " or when only the fragment is checked) | fragment of the message.\n")
    for name, data, line, fragment in cases:
        with open(os.path.join(HERE, name), "wb") as f:
            f.write(data)
        manifest.write(f"{name} | {line if line else '-'} | {fragment}\n")
print(f"{len(cases)} cases")
