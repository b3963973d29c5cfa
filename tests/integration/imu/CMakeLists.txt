hesa_test(test_imu_serial_pty SOURCES test_serial_pty.cpp DEPS hesa::drivers LABELS integration
  TIMEOUT 600)
hesa_test(test_imu_device_manager SOURCES test_device_manager.cpp DEPS hesa::drivers
  LABELS integration)
# The i2c path against the kernel's i2c-stub, in a user-mode-linux guest (label: kernel). The
# binary itself is not registered: it only passes inside the guest.
add_executable(test_imu_i2c_stub test_i2c_stub.cpp)
target_link_libraries(test_imu_i2c_stub PRIVATE hesa::warnings GTest::gtest GTest::gtest_main
  hesa::drivers)
add_test(NAME imu_i2c_stub_in_uml
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/guest/run-in-uml.sh --modules i2c-dev
          --setup "modprobe -d $HESA_GUEST_MODROOT i2c-stub chip_addr=0x68,0x69" --timeout 240 --
          $<TARGET_FILE:test_imu_i2c_stub> --gtest_color=no)
set_tests_properties(imu_i2c_stub_in_uml PROPERTIES LABELS "kernel" TIMEOUT 300
  FAIL_REGULAR_EXPRESSION "\\[  FAILED  \\]|run-in-uml: FAIL|0 tests from")
# hesa record / imu status / imu emulate end to end on a pty.
add_test(NAME imu_record_smoke
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/record_smoke.sh $<TARGET_FILE:hesa> ${PROJECT_SOURCE_DIR})
set_tests_properties(imu_record_smoke PROPERTIES LABELS "integration" TIMEOUT 120)
