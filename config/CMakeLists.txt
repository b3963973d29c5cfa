find_package(yaml-cpp REQUIRED)
# The only user of the YAML library.
hesa_library(config DEPS hesa::common PRIVATE_DEPS yaml-cpp)
