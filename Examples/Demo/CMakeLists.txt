# The demo (README's first command): Example 3 of the paper through the VTK
# pipeline, results as .vtp, .csv and a PNG rendered offscreen.
if (VTKCVT_BUILD_FILTERS AND TARGET VTK::RenderingOpenGL2 AND TARGET VTK::IOXML
    AND TARGET VTK::IOImage AND TARGET VTK::RenderingAnnotation)
  add_executable(cvt_demo CVTDemo.cxx)
  target_link_libraries(cvt_demo PRIVATE
    vtkCVT::FiltersCVT VTK::IOXML VTK::IOImage VTK::RenderingCore
    VTK::RenderingOpenGL2 VTK::RenderingAnnotation VTK::RenderingFreeType)
  target_include_directories(cvt_demo PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/..")
  # Registers the OpenGL and FreeType implementations with VTK's factories.
  vtk_module_autoinit(TARGETS cvt_demo
    MODULES VTK::RenderingOpenGL2 VTK::RenderingFreeType)
  set_target_properties(cvt_demo PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
endif ()

# The demo as a smoke test: it must finish and write its four files
# (its numbers are checked by the paper-reproduction tests).
find_program(VTKCVT_XVFB_RUN xvfb-run)
if (TARGET cvt_demo AND VTKCVT_BUILD_TESTING AND VTKCVT_XVFB_RUN)
  add_test(NAME demo_example3
    COMMAND "${VTKCVT_XVFB_RUN}" -a -s "-screen 0 1280x1024x24"
      "$<TARGET_FILE:cvt_demo>" "${CMAKE_CURRENT_BINARY_DIR}/demo-out")
  set_tests_properties(demo_example3 PROPERTIES TIMEOUT 300)
endif ()
