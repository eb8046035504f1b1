# One GoogleTest executable per file: TestXxx.cpp -> test_core_xxx.
file(GLOB cvt_core_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Test*.cpp")
foreach (test_source IN LISTS cvt_core_tests)
  get_filename_component(test_name "${test_source}" NAME_WE)
  string(REGEX REPLACE "^Test" "" test_name "${test_name}")
  string(TOLOWER "${test_name}" test_name)
  cvt_add_gtest(test_core_${test_name} "${test_source}")
endforeach ()
