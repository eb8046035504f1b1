# Paper reproductions and benchmarks (the demo and the CLI join here).
add_subdirectory(Paper)
add_subdirectory(Benchmarks)
add_subdirectory(Demo)
