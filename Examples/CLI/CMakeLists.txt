# cvt, the command-line tool (cvt --help). Polygon input works with the
# planar vtkCVTFilter; the volume and surface commands switch on by
# themselves when their filters are part of the source tree, and until then
# say that this build does not support them.
if (NOT (VTKCVT_BUILD_FILTERS AND TARGET VTK::IOXML AND TARGET VTK::IOGeometry
    AND TARGET VTK::IOPLY AND TARGET VTK::FiltersGeometry))
  return ()
endif ()

add_executable(cvt
  cvt.cxx
  CommandLine.cxx
  DomainReader.cxx
  ProgressBar.cxx
  VTKMessages.cxx
  vtkCVTOFFReader.cxx)
target_link_libraries(cvt PRIVATE
  vtkCVT::FiltersCVT VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel
  VTK::IOXML VTK::IOGeometry VTK::IOPLY VTK::FiltersGeometry)
set_target_properties(cvt PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

# The volume path of vtkCVTFilter uses the 3D objective; the surface command
# needs vtkCCVTRemesher.
file(READ "${PROJECT_SOURCE_DIR}/Filters/vtkCVTFilter.cxx" vtkcvt_filter_source)
string(FIND "${vtkcvt_filter_source}" "VolumeCVTObjective" vtkcvt_volume_position)
if (vtkcvt_volume_position GREATER -1)
  target_compile_definitions(cvt PRIVATE VTKCVT_CLI_HAVE_VOLUME=1)
endif ()
if (EXISTS "${PROJECT_SOURCE_DIR}/Filters/vtkCCVTRemesher.h")
  target_compile_definitions(cvt PRIVATE VTKCVT_CLI_HAVE_SURFACE=1)
endif ()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  "${PROJECT_SOURCE_DIR}/Filters/vtkCVTFilter.cxx")

if (VTKCVT_BUILD_TESTING)
  add_subdirectory("${PROJECT_SOURCE_DIR}/Testing/CLI" "${CMAKE_BINARY_DIR}/Testing/CLI")
endif ()
