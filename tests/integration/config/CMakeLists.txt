# `hesa config check` / `hesa config schema` end to end: output and exit codes (0 ok, 1 refused).
set(hesa_exe $<TARGET_FILE:hesa>)
add_test(NAME S34_hesa_config_check_default_file_ok
  COMMAND ${hesa_exe} config check ${PROJECT_SOURCE_DIR}/config/hesa.yaml)
set_tests_properties(S34_hesa_config_check_default_file_ok PROPERTIES LABELS integration
  PASS_REGULAR_EXPRESSION "config/hesa.yaml: ok \\(113 keys; 31 safety keys\\)")

# A refused file: exit code exactly 1 and the message on stderr.
add_test(NAME S34_hesa_config_check_bad_file_exit_1
  COMMAND bash -c "out=$(\"$0\" config check \"$1\" 2>&1); rc=$?; echo \"$out\"; [ $rc -eq 1 ] && [[ $out == *\"safety.torque_max_nm: non-finite value '.nan'\"* ]]"
          ${hesa_exe} ${PROJECT_SOURCE_DIR}/tests/data/config/bad/nan.yaml)
set_tests_properties(S34_hesa_config_check_bad_file_exit_1 PROPERTIES LABELS integration)

add_test(NAME hesa_config_check_without_file_is_usage
  COMMAND bash -c "\"$0\" config check >/dev/null 2>&1; [ $? -eq 2 ]" ${hesa_exe})
set_tests_properties(hesa_config_check_without_file_is_usage PROPERTIES LABELS integration)

add_test(NAME hesa_config_schema_lists_every_key COMMAND ${hesa_exe} config schema)
set_tests_properties(hesa_config_schema_lists_every_key PROPERTIES LABELS integration
  PASS_REGULAR_EXPRESSION "safety\\.torque_max_nm +real +Nm +real in \\[0, 60\\] Nm +REQUIRED")
