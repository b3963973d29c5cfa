hesa_test(test_sim_loop SOURCES test_sim_loop.cpp
  DEPS hesa::app_support hesa::test_allocation_counter LABELS integration
  TIMEOUT 900)
