hesa_bench(bench_analyze SOURCES bench_analyze.cpp DEPS hesa::analysis)
