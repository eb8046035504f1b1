# Paper reproductions, benchmarks, the demo and the command-line tool.
add_subdirectory(Paper)
add_subdirectory(Benchmarks)
add_subdirectory(Demo)
add_subdirectory(CLI)
