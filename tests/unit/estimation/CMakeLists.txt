hesa_test(test_estimation
  SOURCES test_mpu6050_converter.cpp test_thermal_model.cpp test_calibration.cpp
          test_dual_chip_fusion.cpp test_filters.cpp
          test_hip_kinematics.cpp test_segment_alignment.cpp test_device_estimator.cpp
          test_body_estimator.cpp
  DEPS hesa::estimation LABELS unit)
# Its own binary: it replaces the global operator new to count allocations.
hesa_test(test_estimation_alloc SOURCES test_device_alloc.cpp
  DEPS hesa::estimation hesa::test_allocation_counter LABELS unit)
