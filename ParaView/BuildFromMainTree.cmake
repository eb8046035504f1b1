# Included by the top-level CMakeLists.txt when VTKCVT_BUILD_PARAVIEW_PLUGIN
# is ON: configures and builds the plugin project (this folder) as an
# external project in <build>/paraview-plugin, against ParaView's VTK, with
# this build's Core (vtkCVTCoreTargets.cmake). Nothing of ParaView's VTK
# enters the main project: the two meet only through files.
#
# Debian 12's ParaView (5.11) splits into paraview, paraview-dev and
# python3-paraview; the last conflicts with python3-vtk9, which the main
# build needs. scripts/install-paraview.sh therefore unpacks the three
# packages into a private prefix: their CMake files and Python package are
# used from there, pvbatch and the libraries from the installed paraview.
include(ExternalProject)

set(VTKCVT_PARAVIEW_PREFIX "/opt/vtkcvt-paraview" CACHE PATH
  "Where scripts/install-paraview.sh unpacked ParaView's packages")
set(VTKCVT_PARAVIEW_DIR
  "${VTKCVT_PARAVIEW_PREFIX}/usr/lib/x86_64-linux-gnu/cmake/paraview-5.11" CACHE PATH
  "ParaView's CMake folder (holds paraview-config.cmake)")
set(VTKCVT_PARAVIEW_PYTHONPATH
  "${VTKCVT_PARAVIEW_PREFIX}/usr/lib/python3/dist-packages" CACHE PATH
  "ParaView's Python package (paraview, and its own vtkmodules), for pvbatch")
find_program(VTKCVT_PVBATCH pvbatch)
find_program(VTKCVT_MPIEXEC NAMES mpiexec mpirun)

if (NOT EXISTS "${VTKCVT_PARAVIEW_DIR}/paraview-config.cmake")
  message(FATAL_ERROR
    "VTKCVT_BUILD_PARAVIEW_PLUGIN: no paraview-config.cmake in ${VTKCVT_PARAVIEW_DIR}. "
    "Run scripts/install-paraview.sh (as root), or set VTKCVT_PARAVIEW_DIR.")
endif ()

set(VTKCVT_PARAVIEW_PLUGIN_BINARY_DIR "${CMAKE_BINARY_DIR}/paraview-plugin")
ExternalProject_Add(vtkcvt_paraview_plugin
  SOURCE_DIR "${CMAKE_CURRENT_LIST_DIR}"
  BINARY_DIR "${VTKCVT_PARAVIEW_PLUGIN_BINARY_DIR}"
  CMAKE_ARGS
    "-DParaView_DIR=${VTKCVT_PARAVIEW_DIR}"
    "-DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}"
    "-DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}"
    "-DVTKCVT_CORE_TARGETS_FILE=${CMAKE_BINARY_DIR}/vtkCVTCoreTargets.cmake"
  INSTALL_COMMAND ""
  BUILD_ALWAYS ON # its own make decides what is out of date
  DEPENDS cvtcore)

# Where paraview_plugin_build() puts the plugin in that tree.
set(VTKCVT_PARAVIEW_PLUGIN_FILE
  "${VTKCVT_PARAVIEW_PLUGIN_BINARY_DIR}/lib/paraview-5.11/plugins/CVTPlugin/CVTPlugin.so")
