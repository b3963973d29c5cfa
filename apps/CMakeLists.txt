find_package(CLI11 REQUIRED)
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/apps/version.hpp @ONLY)
# apps/support: the composition root's shared parts (the device-file aggregate HesaConfig and its
# schema), used by the hesa command and by tests.
hesa_library(app_support DIR ${CMAKE_CURRENT_SOURCE_DIR}/support
  DEPS hesa::common hesa::estimation hesa::gait hesa::analysis hesa::safety hesa::controller
       hesa::config hesa::drivers
       hesa::sim hesa::controller_runtime hesa::dds)
# Every apps/cmd_*.cpp registers its own subcommand (HESA_REGISTER_COMMAND).
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(hesa ${command_sources})
target_include_directories(hesa PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/include ${PROJECT_SOURCE_DIR})
target_link_libraries(hesa PRIVATE hesa::warnings CLI11::CLI11 hesa::app_support
  hesa::common hesa::estimation hesa::safety hesa::controller hesa::controller_runtime
  hesa::config hesa::drivers hesa::sim)
if(TARGET hesa::dds)
  target_link_libraries(hesa PRIVATE hesa::dds)
endif()
