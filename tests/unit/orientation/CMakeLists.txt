hesa_test(test_orientation_filter SOURCES test_orientation_filter.cpp
          test_orientation_no_allocation.cpp DEPS hesa::estimation
          LABELS unit)
