# The pure controller (strategies, ramps, the Cycle): no Linux, Fast DDS or YAML.
hesa_library(controller SOURCES DEPS hesa::common hesa::estimation hesa::safety)
