# test_orientation_no_allocation.cpp replaces the global operator new of the whole binary
# (counting, otherwise the standard behaviour).
hesa_test(test_orientation_filter SOURCES test_orientation_filter.cpp test_orientation_inputs.cpp
          test_orientation_no_allocation.cpp DEPS hesa::estimation hesa::test_allocation_counter
          LABELS unit)
hesa_test(test_orientation_reference SOURCES test_orientation_reference.cpp
          DEPS hesa::estimation LABELS unit)
target_include_directories(test_orientation_reference PRIVATE ${PROJECT_SOURCE_DIR})
