# The pure controller (strategies, ramps, the Cycle): no Linux, Fast DDS or YAML.
hesa_library(controller DEPS hesa::common hesa::estimation hesa::gait hesa::safety
  EXCLUDE "/controller/runtime/")
# The real-time runner (threads, SCHED_FIFO, mlockall): the one part of controller/ that may
# use Linux headers.
file(GLOB_RECURSE runtime_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/runtime/*.cpp)
if(runtime_sources)
  add_library(hesa_controller_runtime STATIC ${runtime_sources})
  target_link_libraries(hesa_controller_runtime PUBLIC hesa::controller Threads::Threads
                        PRIVATE hesa::warnings)
else()
  add_library(hesa_controller_runtime INTERFACE)
  target_link_libraries(hesa_controller_runtime INTERFACE hesa::controller Threads::Threads)
endif()
add_library(hesa::controller_runtime ALIAS hesa_controller_runtime)
