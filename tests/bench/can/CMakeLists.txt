hesa_bench(bench_can SOURCES bench_can.cpp DEPS hesa::drivers)
