hesa_bench(bench_orientation_filter SOURCES bench_orientation_filter.cpp DEPS hesa::estimation)
