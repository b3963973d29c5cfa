hesa_bench(bench_estimation SOURCES bench_estimation.cpp DEPS hesa::estimation)
target_include_directories(bench_estimation PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/estimation)
