hesa_bench(bench_cycle SOURCES bench_cycle.cpp DEPS hesa::app_support)
