hesa_library(estimation SOURCES DEPS hesa::common)
