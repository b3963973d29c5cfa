hesa_library(safety DEPS hesa::common)
