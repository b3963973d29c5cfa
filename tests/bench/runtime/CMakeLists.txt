# Wake-up latency of the control thread's periodic clock (a bench command, not Google
# Benchmark: it measures a long wall-clock run).
add_executable(bench_wakeup bench_wakeup.cpp)
target_link_libraries(bench_wakeup PRIVATE hesa::warnings hesa::controller_runtime)
