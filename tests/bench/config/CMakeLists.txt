hesa_bench(bench_config SOURCES bench_config.cpp DEPS hesa::app_support hesa::config)
