# libFuzzer targets, built only with the `fuzz` preset (clang; HESA_BUILD_FUZZERS=ON). The preset
# compiles the whole tree with -fsanitize=fuzzer-no-link,address so the library code under test
# is instrumented; each fuzzer links with -fsanitize=fuzzer,address.
#
# Adding a fuzzer is one line:
#   hesa_fuzzer(fuzz_thing SOURCES fuzz_thing.cpp DEPS hesa::drivers CORPUS tests/data/thing/bad)
# CORPUS: seed folders (relative to the repository root). scripts/run-fuzzers.sh builds the
# target `hesa_fuzzers` and runs every fuzzer listed in build/fuzz/fuzzers.txt.
set(HESA_FUZZER_LIST ${PROJECT_BINARY_DIR}/fuzzers.txt)
file(WRITE ${HESA_FUZZER_LIST} "")
add_custom_target(hesa_fuzzers)

function(hesa_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;CORPUS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address)
  target_link_libraries(${name} PRIVATE hesa::warnings ${ARG_DEPS})
  target_compile_definitions(${name} PRIVATE HESA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  add_dependencies(hesa_fuzzers ${name})
  set(seeds "")
  foreach(dir ${ARG_CORPUS})
    list(APPEND seeds ${PROJECT_SOURCE_DIR}/${dir})
  endforeach()
  list(JOIN seeds " " seeds_text)
  file(APPEND ${HESA_FUZZER_LIST} "${name}\t${PROJECT_BINARY_DIR}/fuzz/${name}\t${seeds_text}\n")
endfunction()

hesa_fuzzer(fuzz_config SOURCES fuzz_config.cpp DEPS hesa::app_support hesa::config
  CORPUS tests/data/config/bad tests/data/config/good)
hesa_fuzzer(fuzz_yimu_decoder SOURCES fuzz_yimu_decoder.cpp DEPS hesa::drivers
  CORPUS tests/data/imu/fuzz_corpus)
add_subdirectory(log)
add_subdirectory(can)
