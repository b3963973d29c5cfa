hesa_test(test_assist SOURCES test_assist.cpp DEPS hesa::controller LABELS unit)
