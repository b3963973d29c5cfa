hesa_test(test_sim_kinematics SOURCES test_kinematics.cpp DEPS hesa::sim LABELS unit)
hesa_test(test_sim_sensor_model SOURCES test_sensor_model.cpp DEPS hesa::sim LABELS unit)
hesa_test(test_sim_scenario SOURCES test_scenario.cpp DEPS hesa::sim LABELS unit)
hesa_test(test_sim_output SOURCES test_output.cpp DEPS hesa::sim hesa::drivers LABELS unit)
# Counts heap allocations with a replaced global operator new: its own binary.
hesa_test(test_sim_alloc SOURCES test_alloc.cpp DEPS hesa::sim hesa::test_allocation_counter LABELS unit)
