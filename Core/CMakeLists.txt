# vtkCVT Core: C++17 on CGAL (Epick kernel, exact predicates), Eigen and TBB.
# No VTK here. One concept per file; the folders group them:
#   Common/ errors, random numbers     Domain/ polygons, polyhedra, surfaces
#   Density/ rho                       Integration/ simplex integrals, quadrature
#   Delaunay/ CGAL triangulations      Voronoi/ restricted Voronoi diagrams
#   Objective/ CVT energies            Optimization/ Lloyd, L-BFGS, ...
#   Remesh/ surface remeshing (restricted Delaunay, quality)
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

# TetGen (Debian libtet1.5-dev, AGPL-3.0+) tetrahedralises non-convex surface
# domains once (Domain/SurfaceTetrahedralization.cpp). Optional: without it,
# non-convex surfaces are rejected with a clear error; tet meshes still work.
option(VTKCVT_USE_TETGEN "Tetrahedralise non-convex surface domains with TetGen" ON)
if (VTKCVT_USE_TETGEN)
  find_path(TETGEN_INCLUDE_DIR tetgen.h)
  find_library(TETGEN_LIBRARY NAMES tet)
  if (TETGEN_INCLUDE_DIR AND TETGEN_LIBRARY)
    message(STATUS "TetGen: ${TETGEN_LIBRARY}")
    target_include_directories(cvtcore PRIVATE "${TETGEN_INCLUDE_DIR}")
    target_link_libraries(cvtcore PRIVATE "${TETGEN_LIBRARY}")
    target_compile_definitions(cvtcore PRIVATE CVT_HAVE_TETGEN)
  else ()
    message(WARNING "TetGen not found (apt-get install libtet1.5-dev): non-convex surface "
      "domains will be rejected")
  endif ()
endif ()

