# Reproductions of the paper's experiments (tables printed to stdout).
add_executable(cvt_paper_planar ReproducePlanarExamples.cpp)
target_link_libraries(cvt_paper_planar PRIVATE cvtcore TBB::tbb)
