hesa_test(test_common SOURCES test_common.cpp DEPS hesa::common LABELS unit)
