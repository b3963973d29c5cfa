find_package(CLI11 REQUIRED)
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/apps/version.hpp @ONLY)
add_executable(hesa main.cpp cmd_config.cpp cmd_pending.cpp)
target_include_directories(hesa PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(hesa PRIVATE hesa::warnings CLI11::CLI11
  hesa::common hesa::estimation hesa::safety hesa::controller hesa::config hesa::drivers
  hesa::sim)
