# The vtkCVT::FiltersCVT VTK module (declared in vtk.module beside this file):
# thin VTK adapters over the VTK-free Core, which links in privately.
# Built by vtk_module_build() from the top-level CMakeLists.txt.
set(classes
  vtkCCVTRemesher
  vtkCVTFilter)

set(private_sources
  vtkCVTConversion.cxx
  vtkCVTProblem.cxx
  vtkCVTVolumeConversion.cxx)
set(private_headers
  vtkCVTConversion.h
  vtkCVTFaceTriangulation.h
  vtkCVTGridConversion.h
  vtkCVTInputArrays.h
  vtkCVTOutputArrays.h
  vtkCVTPointSpread.h
  vtkCVTProblem.h
  vtkCVTVolumeConversion.h)

vtk_module_add_module(vtkCVT::FiltersCVT
  CLASSES ${classes}
  SOURCES ${private_sources}
  PRIVATE_HEADERS ${private_headers})
vtk_module_link(vtkCVT::FiltersCVT PRIVATE cvtcore)
vtk_module_compile_options(vtkCVT::FiltersCVT PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wno-unused-parameter>)
