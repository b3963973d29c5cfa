hesa_test(test_periodic_clock SOURCES test_periodic_clock.cpp DEPS hesa::controller_runtime
  LABELS unit)
