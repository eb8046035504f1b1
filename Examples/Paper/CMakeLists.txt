# Reproductions of the paper's experiments (tables printed to stdout).
add_executable(cvt_paper_planar ReproducePlanarExamples.cpp)
target_link_libraries(cvt_paper_planar PRIVATE cvtcore TBB::tbb)
add_executable(cvt_paper_table4 ReproduceTableIV.cpp)
target_link_libraries(cvt_paper_table4 PRIVATE cvtcore TBB::tbb)
