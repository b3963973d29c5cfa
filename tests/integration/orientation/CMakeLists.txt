hesa_test(test_walking_orientation SOURCES test_walking_orientation.cpp
          DEPS hesa::estimation hesa::drivers LABELS integration)
