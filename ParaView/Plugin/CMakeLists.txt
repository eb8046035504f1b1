# The plugin: vtkCVT's VTK module (Filters/vtk.module) and the ParaView
# adapters (../Adapters), wrapped for ParaView's client-server layer, with the
# server-manager XML that makes them ParaView filters.
paraview_add_plugin(CVTPlugin
  VERSION "${PROJECT_VERSION}"
  MODULES vtkCVT::FiltersCVT vtkCVT::ParaViewAdapters
  MODULE_FILES
    "${vtkcvt_source_dir}/Filters/vtk.module"
    "${CMAKE_CURRENT_SOURCE_DIR}/../Adapters/vtk.module"
  SERVER_MANAGER_XML CVTFilters.xml)
