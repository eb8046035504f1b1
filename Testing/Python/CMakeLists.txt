# Python tests of the wrapped module, run by the interpreter the module was
# built for (/usr/bin/python3 on Debian): TestXxx.py -> python_xxx. Each test
# finds the package and the module library of this build tree by itself.
file(GLOB cvt_python_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Test*.py")
foreach (test_source IN LISTS cvt_python_tests)
  get_filename_component(test_name "${test_source}" NAME_WE)
  string(REGEX REPLACE "^Test" "" test_name "${test_name}")
  string(TOLOWER "${test_name}" test_name)
  add_test(NAME python_${test_name}
    COMMAND "${Python3_EXECUTABLE}" "${test_source}")
  set_tests_properties(python_${test_name} PROPERTIES
    TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${VTKCVT_BUILD_PYTHONPATH};LD_LIBRARY_PATH=${VTKCVT_BUILD_LIBRARY_DIR}")
endforeach ()

# The README's Python example against the build tree and against a
# `cmake --install` of it (into this folder), each in a clean environment.
add_test(NAME python_guide_build_tree
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/GuideExample.py" build
    "${VTKCVT_BUILD_PYTHONPATH}" "${CMAKE_CURRENT_BINARY_DIR}/guide-build-tree")
add_test(NAME python_guide_installed
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/GuideExample.py" install
    "${CMAKE_BINARY_DIR}" "${CMAKE_COMMAND}" "${CMAKE_CURRENT_BINARY_DIR}/guide-installed")
set_tests_properties(python_guide_build_tree python_guide_installed PROPERTIES TIMEOUT 300)
