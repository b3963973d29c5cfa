hesa_test(test_walking_orientation SOURCES test_walking_orientation.cpp
          DEPS hesa::estimation hesa::drivers LABELS integration)

# hesa orientation's starting bias (--bias-from-rest, --bias) on generated files with a known bias.
add_test(NAME hesa_orientation_bias_from_rest
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bias_from_rest.sh $<TARGET_FILE:hesa>)
set_tests_properties(hesa_orientation_bias_from_rest PROPERTIES LABELS integration)
