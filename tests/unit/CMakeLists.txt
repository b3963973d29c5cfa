hesa_test(test_common SOURCES test_common.cpp DEPS hesa::common LABELS unit)
# Each module's tests live in their own subfolder (tests/unit/<module>/CMakeLists.txt).
hesa_add_subfolders()
