# The yIMU decoder fuzzer (libFuzzer; `fuzz` preset). Uses the shared hesa_fuzzer() when
# tests/fuzz/CMakeLists.txt defines it, otherwise builds the target itself.
if(HESA_BUILD_FUZZERS)
  if(COMMAND hesa_fuzzer)
    hesa_fuzzer(fuzz_yimu_decoder SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/../fuzz_yimu_decoder.cpp
      DEPS hesa::drivers)
  else()
    add_executable(fuzz_yimu_decoder ${CMAKE_CURRENT_SOURCE_DIR}/../fuzz_yimu_decoder.cpp)
    target_compile_options(fuzz_yimu_decoder PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(fuzz_yimu_decoder PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(fuzz_yimu_decoder PRIVATE hesa::warnings hesa::drivers)
  endif()
endif()
