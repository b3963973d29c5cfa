hesa_test(test_calibrate_thermal SOURCES test_calibrate_thermal.cpp
  DEPS hesa::app_support hesa::drivers hesa::estimation LABELS integration)
target_include_directories(test_calibrate_thermal PRIVATE ${PROJECT_SOURCE_DIR})
