# Kernel-path tests: the SocketCAN transport and both actuators against a real kernel CAN stack
# (vcan0 in a User-Mode Linux guest, scripts/guest/run-in-uml.sh). This machine's kernel has no
# AF_CAN, so the binary is never run on the host; if the guest cannot boot the test fails.
add_executable(test_socketcan_kernel test_socketcan_kernel.cpp)
target_link_libraries(test_socketcan_kernel PRIVATE hesa::warnings GTest::gtest GTest::gtest_main
                      hesa::drivers)
set(hesa_guest ${PROJECT_SOURCE_DIR}/scripts/guest/run-in-uml.sh --modules vcan,can-raw
    --vcan vcan0 --timeout 240 --)
foreach(group Filters Loopback ErrorFrames RoundTrip Actuators)
  string(TOLOWER ${group} lower)
  add_test(NAME kernel_can_${lower}
    COMMAND ${hesa_guest} $<TARGET_FILE:test_socketcan_kernel> --gtest_filter=Kernel${group}.*
            --gtest_color=no)
  set_tests_properties(kernel_can_${lower} PROPERTIES LABELS "kernel;integration" TIMEOUT 300
    FAIL_REGULAR_EXPRESSION "\\[  FAILED  \\]|run-in-uml: FAIL|0 tests from")
endforeach()
