"""The Python API in one script: a domain, the CVT filter, files.

    PYTHONPATH=build/lib/python3/dist-packages /usr/bin/python3 planar_cvt.py [OUTPUT_DIR]

The domain is a 4 x 3 rectangle with a round hole (a polygon with 40
vertices), the density rho(x, y) = 1 + x^2 (a vtkQuadric); 400 sites, L-BFGS
to |grad F| <= 1e-7 M L / 8 (the default scale-free rule: M = int rho, L =
sqrt(area); 8 for [-1,1]^2 with rho = 1). Writes OUTPUT_DIR/cells.vtp (the Voronoi cells: SiteId,
Mass, Centroid, Energy), OUTPUT_DIR/sites.vtp (Mass, Gradient) and
OUTPUT_DIR/history.csv, and prints a summary.
"""
import math
import os
import sys

import vtkcvt  # vtkCVT's wrapped filters; imports the VTK modules it needs
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData, vtkQuadric
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

output = sys.argv[1] if len(sys.argv) > 1 else "."
os.makedirs(output, exist_ok=True)

# 1. The domain: one polygon per loop; a loop inside another is a hole.
points = vtkPoints()
points.SetDataTypeToDouble()
loops = vtkCellArray()
outer = [(0, 0), (4, 0), (4, 3), (0, 3)]
hole = [(1.2 + 0.6 * math.cos(2 * math.pi * k / 40), 1.5 + 0.6 * math.sin(2 * math.pi * k / 40))
        for k in range(40)]
for loop in (outer, hole):
    loops.InsertNextCell(len(loop))
    for x, y in loop:
        loops.InsertCellPoint(points.InsertNextPoint(x, y, 0.0))
domain = vtkPolyData()
domain.SetPoints(points)
domain.SetPolys(loops)

# 2. The density: any vtkImplicitFunction, positive on the domain.
rho = vtkQuadric()
rho.SetCoefficients(1, 0, 0, 0, 0, 0, 0, 0, 0, 1)  # x^2 + 1

# 3. The filter.
cvt = vtkcvt.vtkCVTFilter()
cvt.SetInputData(domain)
cvt.SetNumberOfSites(400)
cvt.SetRandomSeed(7)
cvt.SetDensityFunction(rho)
cvt.SetMethodToLBFGS()  # or SetMethodToLloyd()
cvt.SetGradientTolerance(1e-7)  # scaled to the domain: |grad F| <= 1e-7 M L / (M0 L0)
cvt.SetMaximumNumberOfIterations(1000)
cvt.Update()

cells = cvt.GetOutput(0)          # vtkPolyData (a vtkUnstructuredGrid for volumes)
sites = cvt.GetSitesOutput()      # vtkPolyData
history = cvt.GetHistoryOutput()  # vtkTable
if cells.GetNumberOfCells() == 0:
    sys.exit("the CVT failed (the error is printed above)")

# 4. Files: .vtp for polygonal data (a volume's cells would go to .vtu with
#    vtkXMLUnstructuredGridWriter).
for data, name in ((cells, "cells.vtp"), (sites, "sites.vtp")):
    writer = vtkXMLPolyDataWriter()
    writer.SetInputData(data)
    writer.SetFileName(os.path.join(output, name))
    writer.Write()
with open(os.path.join(output, "history.csv"), "w") as f:
    columns = [history.GetColumnName(c) for c in range(history.GetNumberOfColumns())]
    f.write(",".join(columns) + "\n")
    for r in range(history.GetNumberOfRows()):
        f.write(",".join(repr(history.GetValue(r, c).ToDouble()) for c in range(len(columns))) + "\n")

fd = cells.GetFieldData()
mass = cells.GetCellData().GetArray("Mass")
print("%s: %s after %d iterations, F = %.8e, |grad F| = %.2e" % (
    fd.GetAbstractArray("Optimizer").GetValue(0), fd.GetAbstractArray("StopReason").GetValue(0),
    fd.GetArray("Iterations").GetValue(0), fd.GetArray("Energy").GetValue(0),
    fd.GetArray("GradientNorm").GetValue(0)))
print("%d cells, total mass %.10f; wrote cells.vtp, sites.vtp, history.csv in %s" % (
    cells.GetNumberOfCells(), sum(mass.GetValue(i) for i in range(mass.GetNumberOfTuples())), output))
