find_package(GTest REQUIRED)
include(GoogleTest)

# cvt_add_gtest(<name> <sources>... [LIBS <libs>...]): one executable per
# test file, its tests registered with CTest when the tests run.
function(cvt_add_gtest name)
  cmake_parse_arguments(arg "" "" "LIBS" ${ARGN})
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE cvtcore GTest::gtest GTest::gtest_main ${arg_LIBS})
  target_compile_definitions(${name} PRIVATE
    VTKCVT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/Testing/Data")
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST
    PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(Core)
if (VTKCVT_BUILD_FILTERS)
  add_subdirectory(Filters)
  add_subdirectory(Python)
endif ()
# Testing/CLI is added by Examples/CLI, after the tool's target exists.
if (VTKCVT_BUILD_PARAVIEW_PLUGIN)
  add_subdirectory(ParaView)
endif ()
