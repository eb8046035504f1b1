"""vtkCCVTRemesher end to end from /usr/bin/python3: a triangulated sphere
(vtkSphereSource) remeshed to 300 vertices by L-BFGS; the three outputs and
their arrays, the partition of the area; a bad input reported as an error
with empty outputs."""
import math
import unittest

import vtkcvt
from vtkmodules.vtkCommonCore import VTK_STRING, vtkCommand
from vtkmodules.vtkCommonDataModel import vtkPolyData
from vtkmodules.vtkFiltersSources import vtkSphereSource


def sphere():
    source = vtkSphereSource()
    source.SetRadius(1.0)
    source.SetThetaResolution(48)
    source.SetPhiResolution(48)
    source.SetOutputPointsPrecision(1)  # double
    source.Update()
    return source.GetOutput()


def area(pd):
    total = 0.0
    for c in range(pd.GetNumberOfCells()):
        ids = pd.GetCell(c).GetPointIds()
        a, b, p = (pd.GetPoint(ids.GetId(k)) for k in range(3))
        u = [b[k] - a[k] for k in range(3)]
        v = [p[k] - a[k] for k in range(3)]
        w = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
        total += 0.5 * math.sqrt(sum(x * x for x in w))
    return total


class ErrorCatcher:
    CallDataType = VTK_STRING

    def __init__(self, *objects):
        self.messages = []
        for o in objects:
            o.AddObserver(vtkCommand.ErrorEvent, self)

    def __call__(self, caller, event, message=None):
        self.messages.append(str(message))


class TestCCVTRemesher(unittest.TestCase):
    def test_sphere(self):
        surface = sphere()
        remesher = vtkcvt.vtkCCVTRemesher()
        remesher.SetInputData(surface)
        remesher.SetNumberOfSites(300)
        remesher.SetMaximumNumberOfIterations(50)
        remesher.Update()

        remesh = remesher.GetOutput()
        self.assertEqual(remesh.GetNumberOfPoints(), 300)
        self.assertEqual(remesh.GetNumberOfPolys(), 2 * 300 - 4)  # closed, genus 0
        mass = remesh.GetPointData().GetArray("Mass")
        self.assertAlmostEqual(sum(mass.GetValue(i) for i in range(300)), area(surface), places=9)
        report = remesh.GetFieldData().GetAbstractArray("MeshReport").GetValue(0)
        self.assertEqual(report, "596 triangles")

        cells = remesher.GetCellsOutput()
        for name in ("SiteId", "Mass", "Centroid", "Energy"):
            self.assertEqual(cells.GetCellData().GetArray(name).GetNumberOfTuples(), cells.GetNumberOfCells())
        history = remesher.GetHistoryOutput()
        self.assertGreater(history.GetNumberOfRows(), 1)
        self.assertEqual(history.GetColumnName(0), "Iteration")
        self.assertEqual(remesher.GetMethodAsString(), "LBFGS")

    def test_bad_input(self):
        remesher = vtkcvt.vtkCCVTRemesher()
        remesher.SetInputData(vtkPolyData())
        errors = ErrorCatcher(remesher, remesher.GetExecutive())
        remesher.Update()
        self.assertTrue(any("empty" in m for m in errors.messages), errors.messages)
        self.assertEqual(remesher.GetOutput().GetNumberOfPoints(), 0)
        self.assertEqual(remesher.GetCellsOutput().GetNumberOfCells(), 0)


if __name__ == "__main__":
    unittest.main()
