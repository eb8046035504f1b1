# The ParaView plugin of vtkCVT ("CVT Tessellation"), a CMake project of its
# own: it is configured in a build tree of its own against ParaView's bundled
# VTK (libvtk*-pv5.11.so), never beside the system VTK that the rest of vtkCVT
# builds on. Both define the VTK:: targets, and a module built for one VTK
# crashes in a process that loaded the other.
#
#   cmake -S ParaView -B build-plugin -DParaView_DIR=<ParaView's CMake folder>
#   cmake --build build-plugin
#
# The top-level option VTKCVT_BUILD_PARAVIEW_PLUGIN does this as part of the
# main build (in <build>/paraview-plugin) and reuses that build's Core.
cmake_minimum_required(VERSION 3.16)
# C as well: ParaView's VTK finds MPI (MPI::MPI_C), which needs the C compiler.
project(vtkCVTParaViewPlugin VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()
set(BUILD_SHARED_LIBS ON)
include(GNUInstallDirs)

get_filename_component(vtkcvt_source_dir "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)

# The server-manager and client-server parts are what a plugin of filters
# needs; naming them keeps ParaView's Qt parts (and Qt's CMake files) out.
find_package(ParaView 5.10 REQUIRED COMPONENTS RemotingCore RemotingServerManager)
if (NOT PARAVIEW_USE_PYTHON)
  message(STATUS "vtkCVT plugin: this ParaView has no Python; pvbatch tests will not run")
endif ()

# The VTK-free Core. A vtkCVT build tree exports its static cvtcore
# (<build>/vtkCVTCoreTargets.cmake); reusing it saves compiling the CGAL
# translation units twice. Core is plain C++17, so it mixes with any VTK.
find_package(CGAL 5.4 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
set(VTKCVT_CORE_TARGETS_FILE "" CACHE FILEPATH
  "vtkCVTCoreTargets.cmake of a vtkCVT build tree (empty: build Core here)")
if (VTKCVT_CORE_TARGETS_FILE)
  include("${VTKCVT_CORE_TARGETS_FILE}")
else ()
  add_subdirectory("${vtkcvt_source_dir}/Core" Core)
endif ()

paraview_plugin_scan(
  PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
  PROVIDES_PLUGINS vtkcvt_plugins
  ENABLE_BY_DEFAULT ON)
paraview_plugin_build(
  PLUGINS ${vtkcvt_plugins}
  RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
  LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  LIBRARY_SUBDIRECTORY "paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/plugins"
  DISABLE_XML_DOCUMENTATION ON) # the XML documentation needs Qt's help tools
