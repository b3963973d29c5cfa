hesa_library(sim DEPS hesa::common hesa::estimation hesa::drivers)
