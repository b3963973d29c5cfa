# Offline IMU characterisation (Allan deviation, PSD, noise distribution, Markov drift,
# temperature fits) and the report of `hesa analyze`. Not pure: it starts threads, writes files
# and runs gnuplot; nothing on the control path uses it.
hesa_library(analysis DEPS hesa::estimation hesa::common Threads::Threads)
target_compile_options(hesa_analysis PRIVATE -fno-math-errno)
