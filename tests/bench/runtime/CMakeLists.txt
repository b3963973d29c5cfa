# Wake-up latency of the control thread's periodic clock (a bench command, not Google
# Benchmark: it measures a long wall-clock run).
add_executable(bench_wakeup bench_wakeup.cpp)
target_link_libraries(bench_wakeup PRIVATE hesa::warnings hesa::controller_runtime)
# DDS one-way latency of the state topic across two processes (bench command).
if(TARGET hesa::dds)
  add_executable(bench_dds_latency bench_dds_latency.cpp)
  target_link_libraries(bench_dds_latency PRIVATE hesa::warnings hesa::controller_runtime hesa::dds)
endif()
