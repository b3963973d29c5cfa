hesa_test(test_log_formats
  SOURCES test_raw_log.cpp test_raw_log_parallel.cpp test_imu_csv.cpp test_replay_out.cpp test_bad_corpus.cpp
          test_reference_data.cpp test_raw_reorder.cpp test_angle_csv.cpp test_phase_csv.cpp test_event_log.cpp
  DEPS hesa::drivers LABELS unit)
# Reading recordings cut by a crash, a power cut or a full disk (S32), corrupt time stamps.
hesa_test(test_log_recovery SOURCES test_log_recovery.cpp DEPS hesa::drivers LABELS unit)
