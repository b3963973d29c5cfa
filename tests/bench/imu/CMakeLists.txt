hesa_bench(bench_imu SOURCES bench_imu.cpp DEPS hesa::drivers)
