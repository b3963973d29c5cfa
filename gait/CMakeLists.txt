# Gait phase and gait events (pure: no Linux, Fast DDS or YAML): the phase-portrait and the
# adaptive-oscillator estimators of docs/gait.md.
hesa_library(gait DEPS hesa::common)
# Like estimation/: no errno, so a square root is one instruction (the values are the same).
target_compile_options(hesa_gait PRIVATE -fno-math-errno)
