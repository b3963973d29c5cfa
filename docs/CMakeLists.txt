# Documentation only; no build step yet.
add_library(hesa_docs INTERFACE)
add_library(hesa::docs ALIAS hesa_docs)
