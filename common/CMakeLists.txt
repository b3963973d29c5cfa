hesa_library(common DEPS Eigen3::Eigen)
