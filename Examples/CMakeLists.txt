# Paper reproductions, benchmarks, the demo and its pictures, the
# command-line tool.
add_subdirectory(Paper)
add_subdirectory(Benchmarks)
add_subdirectory(Demo)
add_subdirectory(Pictures)
add_subdirectory(CLI)
