cmake_minimum_required(VERSION 3.25)
project(hesa VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HESA_BUILD_TESTS "Build the tests" ON)
option(HESA_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(HESA_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)

# Warnings: an INTERFACE target linked only into the project's own targets, never global flags.
add_library(hesa_warnings INTERFACE)
target_compile_options(hesa_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Werror
  # GCC 12 reports false -Wrestrict positives inside std::string concatenation (GCC bug 105329).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
add_library(hesa::warnings ALIAS hesa_warnings)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

# The pure base: gets Eigen's include path and the repository root, nothing else.
add_library(hesa_pure_base INTERFACE)
target_include_directories(hesa_pure_base INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(hesa_pure_base INTERFACE Eigen3::Eigen)

include(cmake/hesa.cmake)

add_subdirectory(common)
add_subdirectory(gait)
add_subdirectory(estimation)
add_subdirectory(analysis)
add_subdirectory(safety)
add_subdirectory(controller)
add_subdirectory(config)
add_subdirectory(drivers)
add_subdirectory(sim)
add_subdirectory(apps)
add_subdirectory(docs)
add_subdirectory(packaging)
if(HESA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
