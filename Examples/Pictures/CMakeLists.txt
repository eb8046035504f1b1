# The demo's pictures (make_pictures.sh, run by scripts/demo.sh) as a test:
# they must be produced and be real pictures (demo_pictures).
if (VTKCVT_BUILD_TESTING AND TARGET cvt_demo AND TARGET cvt_paper_planar)
  add_test(NAME demo_pictures
    COMMAND "${Python3_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/Testing/Demo/TestDemoPictures.py"
      "${CMAKE_CURRENT_SOURCE_DIR}/make_pictures.sh" "${CMAKE_BINARY_DIR}"
      "${CMAKE_CURRENT_BINARY_DIR}/pictures")
  set_tests_properties(demo_pictures PROPERTIES TIMEOUT 600)
endif ()
