hesa_bench(bench_safety SOURCES bench_supervisor.cpp DEPS hesa::safety)
