# Accuracy of the estimation and gait-phase pipeline against the sim/ generator's truth and the
# real walking log (the accuracy requirements). Release: each test runs in well under 60 s.
hesa_test(test_hip_accuracy SOURCES test_hip_accuracy.cpp
          DEPS hesa::sim hesa::estimation hesa::gait LABELS integration)
target_include_directories(test_hip_accuracy PRIVATE ${PROJECT_SOURCE_DIR})
hesa_test(test_static_fusion SOURCES test_static_fusion.cpp
          DEPS hesa::sim hesa::estimation hesa::gait LABELS integration)
target_include_directories(test_static_fusion PRIVATE ${PROJECT_SOURCE_DIR})
hesa_test(test_gait_phase_accuracy SOURCES test_gait_phase_accuracy.cpp
          DEPS hesa::sim hesa::estimation hesa::gait LABELS integration)
target_include_directories(test_gait_phase_accuracy PRIVATE ${PROJECT_SOURCE_DIR})
hesa_test(test_tum_walk4_replay SOURCES test_tum_walk4_replay.cpp
          DEPS hesa::app_support hesa::drivers hesa::estimation hesa::gait LABELS integration)
target_include_directories(test_tum_walk4_replay PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_tum_walk4_replay PRIVATE HESA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hesa_test(test_standing_no_assist SOURCES test_standing_no_assist.cpp
          DEPS hesa::app_support hesa::sim hesa::controller LABELS integration)
target_include_directories(test_standing_no_assist PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_standing_no_assist PRIVATE HESA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
