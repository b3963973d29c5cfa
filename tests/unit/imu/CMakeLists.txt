hesa_test(test_imu_protocol SOURCES test_yimu_protocol.cpp DEPS hesa::drivers LABELS unit)
