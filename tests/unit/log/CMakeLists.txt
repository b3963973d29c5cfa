hesa_test(test_log_formats
  SOURCES test_bad_corpus.cpp test_reference_data.cpp
  DEPS hesa::drivers LABELS unit)
