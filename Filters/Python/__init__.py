"""vtkCVT: centroidal Voronoi tessellations as VTK filters.

    import vtkcvt
    cvt = vtkcvt.vtkCVTFilter()

The wrapped classes derive from VTK's pipeline classes, so VTK's modules are
imported first (the same VTK the module was built against: Debian's
/usr/bin/python3 with python3-vtk9).
"""
from vtkmodules import vtkCommonCore as _vtkCommonCore  # noqa: F401
from vtkmodules import vtkCommonDataModel as _vtkCommonDataModel  # noqa: F401
from vtkmodules import vtkCommonExecutionModel as _vtkCommonExecutionModel  # noqa: F401

from .vtkCVTFilters import *  # noqa: F401,F403
