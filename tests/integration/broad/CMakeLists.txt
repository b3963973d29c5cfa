hesa_test(test_broad_orientation SOURCES test_broad_orientation.cpp test_broad_reference.cpp
          DEPS hesa::estimation hesa::drivers LABELS integration)
# One test runs `hesa orientation` itself.
add_dependencies(test_broad_orientation hesa)
