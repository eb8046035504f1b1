# GoogleTest executables for the VTK module: TestXxx.cxx -> test_filters_xxx.
file(GLOB cvt_filter_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Test*.cxx")
foreach (test_source IN LISTS cvt_filter_tests)
  get_filename_component(test_name "${test_source}" NAME_WE)
  string(REGEX REPLACE "^Test" "" test_name "${test_name}")
  string(TOLOWER "${test_name}" test_name)
  cvt_add_gtest(test_filters_${test_name} "${test_source}"
    LIBS vtkCVT::FiltersCVT VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel
      VTK::FiltersGeneral VTK::FiltersSources VTK::IOXML)
endforeach ()
