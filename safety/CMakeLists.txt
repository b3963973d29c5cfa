hesa_library(safety SOURCES DEPS hesa::common)
