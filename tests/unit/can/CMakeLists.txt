hesa_test(test_can_codecs
  SOURCES test_ak_mit_codec.cpp test_canopen_codec.cpp test_cia402_codec.cpp
  DEPS hesa::drivers LABELS unit)
