hesa_bench(bench_gait SOURCES bench_gait.cpp DEPS hesa::controller)
# Not a Google Benchmark: a fixed number of ticks for counting instructions under callgrind.
add_executable(gait_tick_count gait_tick_count.cpp)
target_link_libraries(gait_tick_count PRIVATE hesa::warnings hesa::controller)
