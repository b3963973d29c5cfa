# Misleading or unsafe outcomes of the shells, end to end (SAFETY.md S23, S37 and the input
# checks of apps/support/input_checks.hpp): each case runs `hesa` and checks exit code and message.
set(inputs_env HESA=$<TARGET_FILE:hesa> HESA_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    HESA_DEFAULT_DATA_DIR=${PROJECT_SOURCE_DIR}/../shared/data)
foreach(case
    S37_config_check_refuses_torque_max_above_drive_peak
    S37_sim_refuses_to_start_on_torque_max_above_drive_peak
    S37_override_is_printed_at_start_and_recorded
    run_duration_non_finite_or_negative_refused
    numeric_options_refuse_nan_and_inf
    sim_fault_after_scenario_end_refused
    S23_single_chip_log_with_dual_chip_file_refused
    S23_real_walking_log_with_dual_chip_file_names_the_matching_file
    torso_only_log_refused_naming_the_missing_devices
    ticks_from_another_config_refused
    ticks_without_config_id_replay_with_a_note
    S23_chip_reading_all_zeros_is_faulty
    S23_dual_chip_device_losing_chip2_is_faulty
    normal_sim_run_replay_and_run_raise_no_warnings
    duplicated_row_fault_names_device_time_value_and_line
    sim_fault_messages_name_device_time_value)
  add_test(NAME ${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/input_cases.sh ${case})
  set_tests_properties(${case} PROPERTIES LABELS integration ENVIRONMENT "${inputs_env}"
                       TIMEOUT 300)
endforeach()
