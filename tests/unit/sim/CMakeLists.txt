hesa_test(test_sim_kinematics SOURCES test_kinematics.cpp DEPS hesa::sim LABELS unit)
hesa_test(test_sim_sensor_model SOURCES test_sensor_model.cpp DEPS hesa::sim LABELS unit)
hesa_test(test_sim_scenario SOURCES test_scenario.cpp DEPS hesa::sim LABELS unit)
