hesa_bench(bench_log_formats SOURCES bench_log_formats.cpp DEPS hesa::drivers hesa::estimation)
