find_package(benchmark REQUIRED)
# hesa_bench(name SOURCES ... DEPS ...): a Google Benchmark executable (not a ctest test).
function(hesa_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE hesa::warnings benchmark::benchmark benchmark::benchmark_main
                        ${ARG_DEPS})
  target_compile_definitions(${name} PRIVATE
    HESA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HESA_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
endfunction()
hesa_add_subfolders()
