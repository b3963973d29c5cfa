# Fuzzers of the data-format readers (drivers/log). Built only with HESA_BUILD_FUZZERS (the
# `fuzz` preset, clang). Uses the config engineer's hesa_fuzzer() (tests/fuzz/CMakeLists.txt)
# when it exists; otherwise defines the two targets directly.
if(HESA_BUILD_FUZZERS)
  if(COMMAND hesa_fuzzer)
    hesa_fuzzer(fuzz_raw_log SOURCES fuzz_raw_log.cpp DEPS hesa::drivers
      CORPUS tests/data/log/good tests/data/log/bad)
    hesa_fuzzer(fuzz_imu_csv SOURCES fuzz_imu_csv.cpp DEPS hesa::drivers
      CORPUS tests/data/log/good tests/data/log/bad)
  else()
    foreach(name fuzz_raw_log fuzz_imu_csv)
      add_executable(${name} ${name}.cpp)
      target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address)
      target_link_options(${name} PRIVATE -fsanitize=fuzzer,address)
      target_link_libraries(${name} PRIVATE hesa::warnings hesa::drivers)
    endforeach()
  endif()
endif()
