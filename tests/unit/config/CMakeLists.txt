hesa_test(test_config_loader SOURCES test_config_loader.cpp DEPS hesa::config LABELS unit)
hesa_test(test_config_files
  SOURCES test_config_corpus.cpp test_config_hesa_yaml.cpp test_config_doc.cpp
    test_config_limits.cpp
  DEPS hesa::app_support hesa::config LABELS unit)
