hesa_library(sim SOURCES DEPS hesa::common)
