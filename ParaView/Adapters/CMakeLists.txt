# vtkCVT::ParaViewAdapters: the vtkCVT filters as the ParaView XML drives them.
vtk_module_add_module(vtkCVT::ParaViewAdapters
  CLASSES vtkPVCVTFilter vtkPVCCVTRemesher
  PRIVATE_HEADERS vtkPVCVTConventions.h)
