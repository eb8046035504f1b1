cmake_minimum_required(VERSION 3.16)
project(vtkCVT VERSION 0.1.0 DESCRIPTION "Fast centroidal Voronoi tessellations as VTK filters" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()

option(VTKCVT_BUILD_FILTERS "Build the VTK module (vtkCVTFilter, ...) and its Python wrapping" ON)
option(VTKCVT_BUILD_TESTING "Build the tests" ON)
option(VTKCVT_BUILD_EXAMPLES "Build the examples and benchmarks" ON)
option(VTKCVT_BUILD_PARAVIEW_PLUGIN
  "Also build the ParaView plugin (ParaView/), in its own build tree <build>/paraview-plugin against ParaView's VTK" OFF)

include(GNUInstallDirs)

# Core: the VTK-free engine.
find_package(CGAL 5.4 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
add_subdirectory(Core)
# Core as an imported target for the ParaView plugin's build tree (ParaView/),
# which reuses this static library instead of compiling Core again.
export(TARGETS cvtcore FILE "${CMAKE_BINARY_DIR}/vtkCVTCoreTargets.cmake")

if (VTKCVT_BUILD_FILTERS)
  # The VTK module lives in Filters/ (Filters/vtk.module). vtk_module_build()
  # add_subdirectory()s the folder of each vtk.module itself, so the scan and
  # build happen here, not in Filters/CMakeLists.txt (which only declares the
  # module's sources).
  set(BUILD_SHARED_LIBS ON) # Python wrapping needs a shared module
  # The module must be built for the interpreter that has the same VTK:
  # Debian's /usr/bin/python3 (python3-vtk9), not a python3 found first on PATH.
  if (NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python with VTK's modules")
  endif ()
  find_package(VTK 9.1 REQUIRED COMPONENTS
    CommonCore CommonDataModel CommonExecutionModel
    FiltersGeneral # the module's vtkDataSetTriangleFilter; tests' vtkCellValidator
    WrappingPythonCore Python
    OPTIONAL_COMPONENTS
    FiltersSources # tests (vtkSphereSource)
    IOXML IOLegacy IOImage IOGeometry IOPLY FiltersGeometry jsoncpp RenderingCore RenderingOpenGL2 RenderingAnnotation
    RenderingFreeType InteractionStyle)
  vtk_module_scan(
    MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Filters/vtk.module"
    REQUEST_MODULES vtkCVT::FiltersCVT
    PROVIDES_MODULES vtkcvt_modules
    ENABLE_TESTS OFF)
  vtk_module_python_default_destination(VTKCVT_PYTHON_DESTINATION)
  vtk_module_build(
    MODULES ${vtkcvt_modules}
    INSTALL_EXPORT vtkCVT
    CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/vtkCVT"
    HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/vtkCVT"
    VERSION "${PROJECT_VERSION}"
    SOVERSION 1
    TEST_DIRECTORY_NAME NONE) # our tests live in Testing/
  vtk_module_wrap_python(
    MODULES ${vtkcvt_modules}
    TARGET vtkCVT::vtkcvtpython
    WRAPPED_MODULES vtkcvt_wrapped_modules
    PYTHON_PACKAGE vtkcvt
    MODULE_DESTINATION "${VTKCVT_PYTHON_DESTINATION}"
    LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/vtkCVT"
    INSTALL_EXPORT vtkCVTPython
    BUILD_STATIC OFF
    INSTALL_HEADERS OFF)
  # VTK writes no __init__.py for the package: ours imports the wrapped classes.
  configure_file(Filters/Python/__init__.py
    "${CMAKE_BINARY_DIR}/${VTKCVT_PYTHON_DESTINATION}/vtkcvt/__init__.py" COPYONLY)
  install(FILES Filters/Python/__init__.py
    DESTINATION "${VTKCVT_PYTHON_DESTINATION}/vtkcvt" COMPONENT python)
  # Where the tests find the package and the module library in the build tree.
  set(VTKCVT_BUILD_PYTHONPATH "${CMAKE_BINARY_DIR}/${VTKCVT_PYTHON_DESTINATION}")
  set(VTKCVT_BUILD_LIBRARY_DIR "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
endif ()

if (VTKCVT_BUILD_PARAVIEW_PLUGIN)
  include(ParaView/BuildFromMainTree.cmake)
endif ()

if (VTKCVT_BUILD_TESTING)
  enable_testing()
  add_subdirectory(Testing)
endif ()

if (VTKCVT_BUILD_EXAMPLES)
  add_subdirectory(Examples)
endif ()
