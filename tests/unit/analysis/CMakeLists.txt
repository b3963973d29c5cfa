hesa_test(test_analyze
  SOURCES test_synthetic_processes.cpp test_generated_static.cpp test_same_results.cpp
  DEPS hesa::analysis hesa::sim LABELS unit)
