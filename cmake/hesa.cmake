# hesa_library(name SOURCES ... DEPS ... PRIVATE_DEPS ...): the library target of one folder,
# `hesa::<name>`. A folder with no sources yet is an INTERFACE library.
function(hesa_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  if(ARG_SOURCES)
    add_library(hesa_${name} STATIC ${ARG_SOURCES})
    target_link_libraries(hesa_${name} PUBLIC hesa_pure_base ${ARG_DEPS}
                                        PRIVATE hesa::warnings ${ARG_PRIVATE_DEPS})
    set_target_properties(hesa_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  else()
    add_library(hesa_${name} INTERFACE)
    target_link_libraries(hesa_${name} INTERFACE hesa_pure_base ${ARG_DEPS})
  endif()
  add_library(hesa::${name} ALIAS hesa_${name})
endfunction()

# hesa_test(name SOURCES ... DEPS ... LABELS ...): a GoogleTest executable registered with ctest.
function(hesa_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE hesa::warnings GTest::gtest GTest::gtest_main ${ARG_DEPS})
  target_compile_definitions(${name} PRIVATE
    HESA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HESA_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT})
endfunction()
