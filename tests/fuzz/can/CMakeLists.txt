# Fuzzer of every CAN decoder and of both actuators' frame handling (S29). Built only with
# HESA_BUILD_FUZZERS (the `fuzz` preset); needs tests/fuzz/CMakeLists.txt to add this folder.
if(HESA_BUILD_FUZZERS AND COMMAND hesa_fuzzer)
  hesa_fuzzer(fuzz_can_frames SOURCES fuzz_can_frames.cpp DEPS hesa::drivers)
endif()
