# Tests of the command-line tool `cvt`, driven from /usr/bin/python3 (which
# also reads the written files with VTK): help, successful runs on each input
# format, and bad input with its exit status and message.
if (NOT TARGET cvt)
  return ()
endif ()
add_test(NAME cli_cvt
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/TestCommandLine.py"
    "$<TARGET_FILE:cvt>" "${PROJECT_SOURCE_DIR}/Testing/Data" "${CMAKE_CURRENT_BINARY_DIR}/cli-out")
set_tests_properties(cli_cvt PROPERTIES
  TIMEOUT 300)
