hesa_library(estimation DEPS hesa::common)
