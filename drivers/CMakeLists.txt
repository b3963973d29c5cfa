# Every edge to the outside: logs, IMU transports, CAN, DDS.
hesa_library(drivers SOURCES DEPS hesa::common Threads::Threads)
