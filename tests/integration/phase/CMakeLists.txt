# `hesa phase` end to end: the binary on generated angle files.
hesa_test(test_hesa_phase
  SOURCES hesa_phase_support.cpp test_hesa_phase_walking.cpp test_hesa_phase_cli.cpp
          DEPS hesa::app_support hesa::drivers hesa::sim LABELS integration)
target_include_directories(test_hesa_phase PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(test_hesa_phase hesa)
# The estimator alone on generated wearers from the spread of people, 0.2-1.8 m/s.
hesa_test(test_gait_spread SOURCES test_gait_spread.cpp DEPS hesa::gait hesa::sim
          LABELS integration)
