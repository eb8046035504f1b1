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

include(GNUInstallDirs)

# Core: the VTK-free engine.
find_package(CGAL 5.4 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
add_subdirectory(Core)

if (VTKCVT_BUILD_FILTERS)
  add_subdirectory(Filters)
endif ()

if (VTKCVT_BUILD_TESTING)
  enable_testing()
  add_subdirectory(Testing)
endif ()

if (VTKCVT_BUILD_EXAMPLES)
  add_subdirectory(Examples)
endif ()
