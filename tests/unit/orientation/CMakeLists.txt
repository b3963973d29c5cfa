hesa_test(test_orientation_filter SOURCES test_orientation_filter.cpp DEPS hesa::estimation
          LABELS unit)
