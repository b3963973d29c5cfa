hesa_test(test_log_formats
  SOURCES test_reference_data.cpp
  DEPS hesa::drivers LABELS unit)
