hesa_bench(bench_sim SOURCES bench_sim.cpp DEPS hesa::sim)
