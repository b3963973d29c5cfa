hesa_library(common SOURCES schema.cpp)
