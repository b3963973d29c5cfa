hesa_test(test_broad_orientation SOURCES test_broad_orientation.cpp DEPS hesa::estimation hesa::drivers
          LABELS integration)
