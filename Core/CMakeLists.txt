# vtkCVT Core: C++17 on CGAL (Epick kernel, exact predicates), Eigen and TBB.
# No VTK here. One concept per file; the folders group them:
#   Common/ errors, random numbers     Domain/ polygons, polyhedra, surfaces
#   Density/ rho                       Integration/ simplex integrals, quadrature
#   Delaunay/ CGAL triangulations      Voronoi/ restricted Voronoi diagrams
#   Objective/ CVT energies            Optimization/ Lloyd, L-BFGS, ...
#   Sampling/ initial sites
file(GLOB_RECURSE cvt_core_sources CONFIGURE_DEPENDS
  "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
file(GLOB_RECURSE cvt_core_headers CONFIGURE_DEPENDS
  "${CMAKE_CURRENT_SOURCE_DIR}/*.h")

add_library(cvtcore STATIC ${cvt_core_sources} ${cvt_core_headers})
add_library(vtkCVT::Core ALIAS cvtcore)
target_include_directories(cvtcore PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/vtkCVT/Core>")
target_link_libraries(cvtcore
  PUBLIC Eigen3::Eigen
  PRIVATE CGAL::CGAL TBB::tbb)
target_compile_options(cvtcore PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wno-unused-parameter>)
