# Every edge to the outside: log formats (log/), IMU transports (imu/), CAN (can/).
# DDS (dds/) is its own target because it carries Fast DDS and generated code.
hesa_library(drivers DEPS hesa::common Threads::Threads EXCLUDE "/drivers/dds/")
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dds/CMakeLists.txt)
  add_subdirectory(dds)
endif()
