# Tests of the command-line tool `cvt`, driven from /usr/bin/python3 (which
# also reads the written files with VTK): help, successful runs on each input
# format, and bad input with its exit status and message. The volume and
# surface expectations follow what the tool was built with.
if (NOT TARGET cvt)
  return ()
endif ()
get_target_property(cvt_definitions cvt COMPILE_DEFINITIONS)
set(cvt_volume 0)
set(cvt_surface 0)
if ("VTKCVT_CLI_HAVE_VOLUME=1" IN_LIST cvt_definitions)
  set(cvt_volume 1)
endif ()
if ("VTKCVT_CLI_HAVE_SURFACE=1" IN_LIST cvt_definitions)
  set(cvt_surface 1)
endif ()
add_test(NAME cli_cvt
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/TestCommandLine.py"
    "$<TARGET_FILE:cvt>" "${PROJECT_SOURCE_DIR}/Testing/Data" "${CMAKE_CURRENT_BINARY_DIR}/cli-out")
set_tests_properties(cli_cvt PROPERTIES
  TIMEOUT 300
  ENVIRONMENT "VTKCVT_CLI_HAVE_VOLUME=${cvt_volume};VTKCVT_CLI_HAVE_SURFACE=${cvt_surface}")
