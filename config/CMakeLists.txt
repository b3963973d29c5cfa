find_package(yaml-cpp REQUIRED)
# The only user of the YAML library.
hesa_library(config DEPS hesa::common PRIVATE_DEPS yaml-cpp)
# GCC 12 at -O3 reports a false -Wrestrict inside std::string concatenation (GCC bug 105329);
# the message-building code here is full of it.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(hesa_config PRIVATE -Wno-restrict)
endif()
