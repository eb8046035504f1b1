# Google Benchmark programs: BenchmarkXxx.cpp -> cvt_benchmark_xxx.
find_package(benchmark REQUIRED)
file(GLOB cvt_benchmarks CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Benchmark*.cpp")
foreach (benchmark_source IN LISTS cvt_benchmarks)
  get_filename_component(name "${benchmark_source}" NAME_WE)
  string(REGEX REPLACE "^Benchmark" "" name "${name}")
  string(TOLOWER "${name}" name)
  add_executable(cvt_benchmark_${name} "${benchmark_source}")
  target_link_libraries(cvt_benchmark_${name} PRIVATE cvtcore TBB::tbb benchmark::benchmark)
  target_compile_definitions(cvt_benchmark_${name} PRIVATE
    VTKCVT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/Testing/Data")
  # Examples/Common: helpers shared by the examples (e.g. the OFF reader).
  target_include_directories(cvt_benchmark_${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/..")
endforeach ()
