hesa_test(test_station_operator SOURCES test_station_operator.cpp test_command_intake.cpp
  DEPS hesa::app_support LABELS unit)
