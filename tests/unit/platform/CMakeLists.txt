hesa_test(test_platform_report SOURCES test_platform_report.cpp test_can_link.cpp
  DEPS hesa::app_support LABELS unit)
