"""vtkCVTFilter end to end from /usr/bin/python3: the paper's octagon domain
(vertices at radius 2), random sites, L-BFGS; arrays, partition, history;
and a bad input reported as an error with empty outputs."""
import math
import unittest

import vtkcvt
from vtkmodules.vtkCommonCore import VTK_STRING, vtkCommand, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData


def octagon(radius=2.0):
    """Regular octagon, vertices at angles k*45 degrees (bbox [-r, r]^2)."""
    points = vtkPoints()
    points.SetDataTypeToDouble()
    polys = vtkCellArray()
    polys.InsertNextCell(8)
    for k in range(8):
        a = k * math.pi / 4
        polys.InsertCellPoint(points.InsertNextPoint(radius * math.cos(a), radius * math.sin(a), 0.0))
    pd = vtkPolyData()
    pd.SetPoints(points)
    pd.SetPolys(polys)
    return pd


class ErrorCatcher:
    """Collects the ErrorEvent messages of the observed objects."""

    CallDataType = VTK_STRING  # VTK passes the message as call data

    def __init__(self, *objects):
        self.messages = []
        for o in objects:
            o.AddObserver(vtkCommand.ErrorEvent, self)

    def __call__(self, caller, event, message=None):
        self.messages.append(str(message))


class CVTFilterTest(unittest.TestCase):
    def test_octagon(self):
        n = 200
        cvt = vtkcvt.vtkCVTFilter()
        cvt.SetInputData(octagon())
        cvt.SetNumberOfSites(n)
        cvt.SetRandomSeed(1)
        cvt.SetMaximumNumberOfIterations(60)
        errors = ErrorCatcher(cvt, cvt.GetExecutive())
        cvt.Update()
        self.assertEqual(errors.messages, [])

        area = 8.0 * math.sqrt(2.0)  # 2 sqrt(2) r^2 with r = 2
        cells = cvt.GetOutput(0)
        self.assertIsInstance(cells, vtkPolyData)
        cd = cells.GetCellData()
        for name, components in (("SiteId", 1), ("Mass", 1), ("Centroid", 3), ("Energy", 1)):
            array = cd.GetArray(name)
            self.assertIsNotNone(array, name)
            self.assertEqual(array.GetNumberOfComponents(), components, name)
            self.assertEqual(array.GetNumberOfTuples(), cells.GetNumberOfCells(), name)
        self.assertGreaterEqual(cells.GetNumberOfCells(), n)
        mass = cd.GetArray("Mass")
        total = sum(mass.GetValue(i) for i in range(mass.GetNumberOfTuples()))
        self.assertAlmostEqual(total, area, delta=1e-10 * area)
        site_ids = {int(cd.GetArray("SiteId").GetValue(i)) for i in range(cells.GetNumberOfCells())}
        self.assertEqual(site_ids, set(range(n)))

        fd = cells.GetFieldData()
        energy = fd.GetArray("Energy").GetValue(0)
        cell_energy = cd.GetArray("Energy")
        self.assertAlmostEqual(
            energy, sum(cell_energy.GetValue(i) for i in range(cell_energy.GetNumberOfTuples())),
            delta=1e-10 * energy)
        iterations = fd.GetArray("Iterations").GetValue(0)
        self.assertTrue(0 < iterations <= 60)
        self.assertTrue(fd.GetAbstractArray("StopReason").GetValue(0))

        sites = cvt.GetSitesOutput()
        self.assertEqual(sites.GetNumberOfPoints(), n)
        self.assertEqual(sites.GetNumberOfVerts(), n)
        self.assertEqual(sites.GetPointData().GetArray("Gradient").GetNumberOfComponents(), 3)
        site_mass = sites.GetPointData().GetArray("Mass")
        self.assertAlmostEqual(sum(site_mass.GetValue(i) for i in range(n)), area, delta=1e-10 * area)
        for i in range(n):
            x, y, z = sites.GetPoint(i)
            self.assertLessEqual(max(abs(x), abs(y)), 2.0)
            self.assertLessEqual(abs(x) + abs(y), 2.0 * math.sqrt(2.0) + 1e-12)

        history = cvt.GetHistoryOutput()
        self.assertEqual(history.GetNumberOfRows(), iterations + 1)
        self.assertEqual([history.GetColumnName(k) for k in range(history.GetNumberOfColumns())],
                         ["Iteration", "Energy", "GradientNorm", "Evaluations", "Seconds"])
        first = history.GetValueByName(0, "Energy").ToDouble()
        last = history.GetValueByName(history.GetNumberOfRows() - 1, "Energy").ToDouble()
        self.assertLess(last, first)
        self.assertAlmostEqual(last, energy, delta=1e-10 * energy)

    def test_bad_input_is_an_error_not_a_crash(self):
        cvt = vtkcvt.vtkCVTFilter()
        cvt.SetInputData(vtkPolyData())
        errors = ErrorCatcher(cvt, cvt.GetExecutive())
        cvt.Update()
        self.assertTrue(any("empty" in m for m in errors.messages), errors.messages)
        self.assertEqual(cvt.GetOutput(0).GetNumberOfCells(), 0)
        self.assertEqual(cvt.GetSitesOutput().GetNumberOfPoints(), 0)
        self.assertEqual(cvt.GetHistoryOutput().GetNumberOfRows(), 0)


if __name__ == "__main__":
    unittest.main()
