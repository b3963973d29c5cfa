hesa_test(test_imu_protocol SOURCES test_yimu_protocol.cpp DEPS hesa::drivers LABELS unit)
hesa_test(test_imu_mpu6050 SOURCES test_mpu6050.cpp DEPS hesa::drivers LABELS unit)
hesa_test(test_imu_truncation SOURCES test_yimu_truncation.cpp DEPS hesa::drivers LABELS unit)
