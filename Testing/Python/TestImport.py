"""The wrapped module imports from /usr/bin/python3 and exposes the filter."""
import unittest

import vtkcvt
from vtkmodules.vtkCommonDataModel import vtkPolyData, vtkSphere, vtkTable
from vtkmodules.vtkCommonExecutionModel import vtkAlgorithm


class ImportTest(unittest.TestCase):
    def test_filter_is_a_vtk_algorithm(self):
        f = vtkcvt.vtkCVTFilter()
        self.assertIsInstance(f, vtkAlgorithm)
        self.assertEqual(f.GetNumberOfInputPorts(), 2)
        self.assertEqual(f.GetNumberOfOutputPorts(), 3)

    def test_properties(self):
        f = vtkcvt.vtkCVTFilter()
        self.assertEqual(f.GetMethodAsString(), "LBFGS")
        f.SetMethodToLloyd()
        self.assertEqual(f.GetMethod(), vtkcvt.vtkCVTFilter.LLOYD)
        f.SetNumberOfSites(2000)
        self.assertEqual(f.GetNumberOfSites(), 2000)
        f.SetRandomSeed(2**40)
        self.assertEqual(f.GetRandomSeed(), 2**40)
        f.SetDensityArrayName("rho")
        self.assertEqual(f.GetDensityArrayName(), "rho")
        s = vtkSphere()
        f.SetDensityFunction(s)
        self.assertIs(f.GetDensityFunction(), s)
        self.assertIn("NumberOfSites: 2000", str(f))

    def test_output_types(self):
        f = vtkcvt.vtkCVTFilter()
        f.SetInputData(vtkPolyData())
        f.UpdateDataObject()
        self.assertIsInstance(f.GetOutputDataObject(0), vtkPolyData)
        self.assertIsInstance(f.GetSitesOutput(), vtkPolyData)
        self.assertIsInstance(f.GetHistoryOutput(), vtkTable)


if __name__ == "__main__":
    unittest.main()
