hesa_test(test_imu_serial_pty SOURCES test_serial_pty.cpp DEPS hesa::drivers LABELS integration
  TIMEOUT 600)
hesa_test(test_imu_device_manager SOURCES test_device_manager.cpp DEPS hesa::drivers
  LABELS integration)
