hesa_test(test_calibrate_thermal SOURCES test_calibrate_thermal.cpp
  DEPS hesa::app_support hesa::drivers hesa::estimation LABELS integration)
target_include_directories(test_calibrate_thermal PRIVATE ${PROJECT_SOURCE_DIR})
hesa_test(test_thermal_calibration_readback
  SOURCES test_thermal_calibration_readback.cpp test_thermal_calibration_refusals.cpp
  DEPS hesa::app_support hesa::drivers hesa::estimation hesa::sim LABELS integration TIMEOUT 300)
target_include_directories(test_thermal_calibration_readback PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_thermal_calibration_readback PRIVATE HESA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
