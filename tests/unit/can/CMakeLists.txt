hesa_test(test_can_codecs
  SOURCES test_ak_mit_codec.cpp test_canopen_codec.cpp test_cia402_codec.cpp
  DEPS hesa::drivers LABELS unit)
hesa_test(test_can_actuators
  SOURCES test_in_process_bus.cpp test_ak_mit_actuator.cpp test_cia402_actuator.cpp
          test_actuator_config.cpp test_bus_load.cpp
  DEPS hesa::drivers LABELS unit)
