# Safety supervisor tests: one per SAFETY.md requirement (named S<n>_...), the mode machine,
# and the randomized property test (HESA_PROPERTY_TICKS overrides its tick count).
hesa_test(test_safety
  SOURCES test_limits.cpp test_watchdogs.cpp test_plausibility.cpp test_mode_machine.cpp
  DEPS hesa::safety LABELS unit)
hesa_test(test_safety_property
  SOURCES test_property.cpp
  DEPS hesa::safety LABELS unit)
hesa_test(test_safety_no_allocation
  SOURCES test_no_allocation.cpp
  DEPS hesa::safety hesa::test_allocation_counter LABELS unit)
