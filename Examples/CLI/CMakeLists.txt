# cvt, the command-line tool (cvt --help): polygon and volume domains with
# vtkCVTFilter, surface remeshing with vtkCCVTRemesher.
if (NOT (VTKCVT_BUILD_FILTERS AND TARGET VTK::IOXML AND TARGET VTK::IOLegacy AND TARGET VTK::IOGeometry
    AND TARGET VTK::IOPLY AND TARGET VTK::IOImage AND TARGET VTK::FiltersGeometry
    AND TARGET VTK::jsoncpp))
  return ()
endif ()

add_executable(cvt
  cvt.cxx
  CommandLine.cxx
  DomainReader.cxx
  PLYHeader.cxx
  ProgressBar.cxx
  VTKMessages.cxx
  vtkCVTGeoJSONReader.cxx
  vtkCVTMSHReader.cxx
  vtkCVTOFFReader.cxx
  vtkCVTShapefileReader.cxx)
target_link_libraries(cvt PRIVATE
  vtkCVT::FiltersCVT VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel
  VTK::IOXML VTK::IOLegacy VTK::IOGeometry VTK::IOPLY VTK::IOImage VTK::FiltersGeometry
  VTK::FiltersGeneral VTK::jsoncpp)
target_include_directories(cvt PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/..")
set_target_properties(cvt PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

if (VTKCVT_BUILD_TESTING)
  add_subdirectory("${PROJECT_SOURCE_DIR}/Testing/CLI" "${CMAKE_BINARY_DIR}/Testing/CLI")
endif ()
