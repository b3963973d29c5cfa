hesa_test(test_broad_orientation SOURCES test_broad_orientation.cpp DEPS hesa::estimation
          LABELS integration)
