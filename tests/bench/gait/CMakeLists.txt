hesa_bench(bench_gait SOURCES bench_gait.cpp DEPS hesa::controller)
