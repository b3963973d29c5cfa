# hesa run: the real-time runner, its DDS telemetry (state, events, device health)
# beside `hesa monitor`, the stalled-subscriber case (S17), the run recording's replay (S33),
# and the missing-hardware errors. Timing numbers are printed, never asserted.
hesa_test(test_run_no_alloc SOURCES test_run_no_alloc.cpp
  DEPS hesa::app_support hesa::test_allocation_counter LABELS integration)

set(run_env HESA=$<TARGET_FILE:hesa> HESA_SOURCE_DIR=${PROJECT_SOURCE_DIR})
foreach(t monitor_netns stalled_subscriber replay_bit_exact missing_hardware strace_control_thread
    sigint_shutdown health_monitor serial_pty simulated_wearer_lag_is_reported
    monitor_two_writers platform_check)
  add_test(NAME hesa_run_${t}
    COMMAND env ${run_env} bash ${CMAKE_CURRENT_SOURCE_DIR}/${t}.sh)
  set_tests_properties(hesa_run_${t} PROPERTIES LABELS integration TIMEOUT 180 RUN_SERIAL TRUE)
endforeach()
