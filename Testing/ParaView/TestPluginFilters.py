"""The ParaView plugin in pvbatch: it loads, "CVT Tessellation" and "CVT
Remesh" run on small inputs, their outputs have the arrays and sizes
vtkCVTFilter and vtkCCVTRemesher document, their properties have the
documented domains, and the history table goes into a Line Chart View.

    pvbatch TestPluginFilters.py PLUGIN OUTPUT_DIR

Run by ctest (paraview_plugin_filters) with PYTHONPATH on ParaView's own
Python package, never on the system VTK's."""
import math
import os
import sys
import unittest

from paraview.simple import (CreateView, Delaunay3D, Delete, LoadPlugin, OutputPort,
                             PolyLineSource, Render, SaveScreenshot, Show, Sphere,
                             Wavelet, XMLPolyDataReader)
from paraview import servermanager
from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkPoints
from vtkmodules.vtkCommonDataModel import VTK_POLYHEDRON, vtkCellArray, vtkPolyData
from vtkmodules.vtkFiltersCore import vtkMassProperties
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

PLUGIN, OUTPUT = sys.argv[1], sys.argv[2]
os.makedirs(OUTPUT, exist_ok=True)
LoadPlugin(PLUGIN, remote=False, ns=globals())

OCTAGON_AREA = 8.0 * math.sqrt(2.0)  # regular octagon, vertices at radius 2


def octagon_source():
    points = []
    for k in range(8):
        a = k * math.pi / 4
        points += [2.0 * math.cos(a), 2.0 * math.sin(a), 0.0]
    return PolyLineSource(Points=points, Closed=1)


def write_square_with_density(path, n=4):
    """[0,1]^2 as an n x n grid of triangle pairs, point array rho = 1 + x
    (linear, so its integral, 3/2, is exact under the filter's rule)."""
    points = vtkPoints()
    points.SetDataTypeToDouble()
    rho = vtkDoubleArray()
    rho.SetName("rho")
    for j in range(n + 1):
        for i in range(n + 1):
            points.InsertNextPoint(i / n, j / n, 0.0)
            rho.InsertNextValue(1.0 + i / n)
    polys = vtkCellArray()
    for j in range(n):
        for i in range(n):
            a, b = j * (n + 1) + i, j * (n + 1) + i + 1
            c, d = a + n + 1, b + n + 1
            for tri in ((a, b, d), (a, d, c)):
                polys.InsertNextCell(3)
                for v in tri:
                    polys.InsertCellPoint(v)
    square = vtkPolyData()
    square.SetPoints(points)
    square.SetPolys(polys)
    square.GetPointData().AddArray(rho)
    writer = vtkXMLPolyDataWriter()
    writer.SetInputData(square)
    writer.SetFileName(path)
    writer.Write()


def write_grid_sites(path, k):
    """k x k points at the cell centres of [0,1]^2: an exact CVT."""
    points = vtkPoints()
    points.SetDataTypeToDouble()
    for j in range(k):
        for i in range(k):
            points.InsertNextPoint((i + 0.5) / k, (j + 0.5) / k, 0.0)
    sites = vtkPolyData()
    sites.SetPoints(points)
    writer = vtkXMLPolyDataWriter()
    writer.SetInputData(sites)
    writer.SetFileName(path)
    writer.Write()


def enclosed_volume(surface):
    """Volume inside a closed, outward-oriented triangle surface, in double
    precision: sum over the triangles of p0 . (p1 x p2) / 6."""
    volume = 0.0
    ids = surface.GetPolys().GetData()
    at = 0
    while at < ids.GetNumberOfTuples():
        k = int(ids.GetValue(at))
        p = [surface.GetPoint(int(ids.GetValue(at + 1 + j))) for j in range(k)]
        for j in range(1, k - 1):  # fan of the polygon
            a, b, c = p[0], p[j], p[j + 1]
            volume += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                       + a[2] * (b[0] * c[1] - b[1] * c[0])) / 6.0
        at += 1 + k
    return abs(volume)


def tetrahedra_volume(grid):
    """Sum of the tetrahedra's volumes |det(b - a, c - a, d - a)| / 6."""
    volume = 0.0
    for c in range(grid.GetNumberOfCells()):
        ids = grid.GetCell(c).GetPointIds()
        a, b, cc, d = (grid.GetPoint(ids.GetId(j)) for j in range(4))
        u, v, w = ([q[i] - a[i] for i in range(3)] for q in (b, cc, d))
        volume += abs(u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0])
                      + u[2] * (v[0] * w[1] - v[1] * w[0])) / 6.0
    return volume


def total(array):
    return sum(array.GetValue(i) for i in range(array.GetNumberOfTuples()))


class PluginFilterTest(unittest.TestCase):
    def check_outputs(self, cvt, sites, cells_type="vtkPolyData"):
        cells = servermanager.Fetch(cvt, idx=0)
        points = servermanager.Fetch(cvt, idx=1)
        history = servermanager.Fetch(cvt, idx=2)
        self.assertEqual(cells.GetClassName(), cells_type)
        self.assertGreaterEqual(cells.GetNumberOfCells(), sites)  # a cell may have pieces
        for name, components in (("SiteId", 1), ("Mass", 1), ("Centroid", 3), ("Energy", 1)):
            array = cells.GetCellData().GetArray(name)
            self.assertIsNotNone(array, name)
            self.assertEqual(array.GetNumberOfTuples(), cells.GetNumberOfCells(), name)
            self.assertEqual(array.GetNumberOfComponents(), components, name)
        site_ids = cells.GetCellData().GetArray("SiteId")
        self.assertEqual({int(site_ids.GetValue(i)) for i in range(site_ids.GetNumberOfTuples())},
                         set(range(sites)))
        for name in ("Energy", "GradientNorm", "Iterations", "Evaluations"):
            self.assertEqual(cells.GetFieldData().GetArray(name).GetNumberOfTuples(), 1, name)
        self.assertIsNotNone(cells.GetFieldData().GetAbstractArray("StopReason"))
        self.assertEqual(points.GetNumberOfPoints(), sites)
        self.assertEqual(points.GetPointData().GetArray("Mass").GetNumberOfTuples(), sites)
        self.assertEqual(points.GetPointData().GetArray("Gradient").GetNumberOfComponents(), 3)
        self.assertEqual(history.GetClassName(), "vtkTable")
        self.assertEqual([history.GetColumnName(c) for c in range(history.GetNumberOfColumns())],
                         ["Iteration", "Energy", "GradientNorm", "Evaluations", "Seconds"])
        iterations = int(cells.GetFieldData().GetArray("Iterations").GetValue(0))
        self.assertEqual(history.GetNumberOfRows(), iterations + 1)  # row 0: initial sites
        return cells, points, history

    def test_domains_of_the_properties(self):
        cvt = CVTTessellation(Input=octagon_source())  # noqa: F821 (from the plugin)
        self.assertEqual(cvt.GetProperty("Method").Available,
                         ["Lloyd", "L-BFGS", "P-L-BFGS", "Newton", "Lloyd-Newton"])
        self.assertEqual(cvt.Method, "L-BFGS")
        self.assertEqual(cvt.NumberOfSites, 100)
        self.assertEqual(cvt.MaximumNumberOfIterations, 1000)
        self.assertAlmostEqual(cvt.GradientTolerance, 1e-7)
        self.assertEqual(cvt.GetProperty("ToleranceMode").Available, ["Absolute", "Scaled"])
        self.assertEqual(cvt.ToleranceMode, "Scaled")
        self.assertEqual(cvt.LBFGSMemory, 7)
        self.assertEqual(cvt.HessianUpdatePeriod, 20)
        self.assertAlmostEqual(cvt.LloydNewtonSwitchTolerance, 1e-6)
        self.assertEqual(cvt.ComputeStability, 1)
        self.assertEqual(cvt.DensityArray, "None")
        self.assertEqual(cvt.GetProperty("DensityFunction").Available,
                         ["None", "Quadric", "Plane", "Sphere", "Box", "Cylinder"])
        self.assertEqual(cvt.GetProperty("DensitySubdivisions").SMProperty.GetDomain("range")
                         .GetMaximum(0), 6)
        Delete(cvt)

    def test_octagon_lbfgs_and_lloyd(self):
        n = 60
        cvt = CVTTessellation(Input=octagon_source())  # noqa: F821
        cvt.NumberOfSites = n
        cvt.RandomSeed = 4
        cvt.MaximumNumberOfIterations = 200
        for method in ("L-BFGS", "Lloyd", "P-L-BFGS", "Newton"):
            cvt.Method = method
            cvt.UpdatePipeline()
            cells, points, history = self.check_outputs(cvt, n)
            stable = cells.GetFieldData().GetArray("IsStable")  # ComputeStability is on
            self.assertIsNotNone(stable, method)
            self.assertEqual(stable.GetNumberOfTuples(), 1)
            self.assertAlmostEqual(total(cells.GetCellData().GetArray("Mass")), OCTAGON_AREA,
                                   delta=1e-9 * OCTAGON_AREA)
            energies = [history.GetValue(r, 1).ToDouble() for r in range(history.GetNumberOfRows())]
            self.assertLess(energies[-1], energies[0])
        # The stopping bound: 1e-7 as given, or scaled from [-1,1]^2 (M L = 8)
        # to the octagon (M L = A^(3/2)).
        cvt.Method = "L-BFGS"
        for mode, bound in (("Absolute", 1e-7), ("Scaled", 1e-7 * OCTAGON_AREA ** 1.5 / 8)):
            cvt.ToleranceMode = mode
            cvt.UpdatePipeline()
            cells, points, history = self.check_outputs(cvt, n)
            said = cells.GetFieldData().GetArray("EffectiveGradientTolerance").GetValue(0)
            self.assertAlmostEqual(said, bound, delta=1e-9 * bound)
        Delete(cvt)

    def test_volumes(self):
        # A closed triangle surface and a tetrahedral mesh of the same convex
        # polyhedron: 3D CVTs whose polyhedral cells fill its volume.
        n = 40
        sphere = Sphere(ThetaResolution=16, PhiResolution=12)
        tets = Delaunay3D(Input=sphere)  # the convex hull: other diagonals than the sphere's
        volumes = {sphere: enclosed_volume(servermanager.Fetch(sphere)),
                   tets: tetrahedra_volume(servermanager.Fetch(tets))}
        for domain, expected in volumes.items():
            cvt = CVTTessellation(Input=domain, NumberOfSites=n, RandomSeed=2,  # noqa: F821
                                  MaximumNumberOfIterations=30)
            cvt.UpdatePipeline()
            cells, _, _ = self.check_outputs(cvt, n, "vtkUnstructuredGrid")
            self.assertTrue(all(cells.GetCellType(c) == VTK_POLYHEDRON
                                for c in range(cells.GetNumberOfCells())))
            self.assertAlmostEqual(total(cells.GetCellData().GetArray("Mass")), expected,
                                   delta=1e-9 * expected, msg=domain.GetXMLName())
            Delete(cvt)
        Delete(tets)
        Delete(sphere)

    def test_images(self):
        # The Wavelet source's image: voxels are a volume, one layer of
        # pixels a planar domain; its point scalars (RTData: > 37 on these
        # extents, negative farther out) can be the density.
        for extent, kind, measure in (([-2, 2, -2, 2, -2, 2], "vtkUnstructuredGrid", 64.0),
                                      ([-4, 4, -2, 2, 0, 0], "vtkPolyData", 32.0)):
            wavelet = Wavelet(WholeExtent=extent)
            wavelet.UpdatePipeline()
            cvt = CVTTessellation(Input=wavelet, NumberOfSites=20,  # noqa: F821
                                  MaximumNumberOfIterations=20)
            self.assertIn("RTData", cvt.GetProperty("DensityArray").Available)
            cvt.UpdatePipeline()
            cells, _, _ = self.check_outputs(cvt, 20, kind)
            self.assertAlmostEqual(total(cells.GetCellData().GetArray("Mass")), measure,
                                   delta=1e-9 * measure)
            cvt.DensityArray = "RTData"
            cvt.UpdatePipeline()
            cells, _, _ = self.check_outputs(cvt, 20, kind)
            self.assertGreater(total(cells.GetCellData().GetArray("Mass")), 37.0 * measure)
            Delete(cvt)
            Delete(wavelet)

    def test_density_array_and_function(self):
        path = os.path.join(OUTPUT, "square_rho.vtp")
        write_square_with_density(path)
        square = XMLPolyDataReader(FileName=[path])
        square.UpdatePipeline()  # the array list comes from the data information
        cvt = CVTTessellation(Input=square)  # noqa: F821
        self.assertIn("rho", cvt.GetProperty("DensityArray").Available)
        self.assertIn("None", cvt.GetProperty("DensityArray").Available)
        cvt.NumberOfSites = 30
        cvt.MaximumNumberOfIterations = 50
        cvt.DensityArray = "rho"  # rho = 1 + x: integral 3/2
        cvt.UpdatePipeline()
        cells, _, _ = self.check_outputs(cvt, 30)
        self.assertAlmostEqual(total(cells.GetCellData().GetArray("Mass")), 1.5, delta=1e-9)

        cvt.DensityArray = "None"
        cvt.DensityFunction = "Quadric"  # rho = 0.5 x^2 + 2: integral 1/6 + 2
        cvt.DensityFunction.QuadricCoefficients = [0.5, 0, 0, 0, 0, 0, 0, 0, 0, 2.0]
        cvt.UpdatePipeline()
        cells, _, _ = self.check_outputs(cvt, 30)
        self.assertAlmostEqual(total(cells.GetCellData().GetArray("Mass")), 2.0 + 1.0 / 6.0,
                               delta=1e-9)

        # Both at once is an error: empty outputs, no crash.
        cvt.DensityArray = "rho"
        cvt.UpdatePipeline()
        self.assertEqual(servermanager.Fetch(cvt, idx=0).GetNumberOfCells(), 0)
        Delete(cvt)
        Delete(square)

    def test_initial_sites_exact_cvt(self):
        domain, grid = os.path.join(OUTPUT, "square_rho.vtp"), os.path.join(OUTPUT, "grid.vtp")
        write_square_with_density(domain)
        write_grid_sites(grid, 4)
        cvt = CVTTessellation(Input=XMLPolyDataReader(FileName=[domain]),  # noqa: F821
                              InitialSites=XMLPolyDataReader(FileName=[grid]))
        cvt.UpdatePipeline()
        cells, points, history = self.check_outputs(cvt, 16)
        # A 4 x 4 grid is a CVT of the unit square: F = A^2 / (6 n).
        self.assertAlmostEqual(cells.GetFieldData().GetArray("Energy").GetValue(0), 1.0 / 96.0,
                               delta=1e-12)
        self.assertEqual(cells.GetFieldData().GetArray("Iterations").GetValue(0), 0)
        Delete(cvt)

    def test_history_in_a_line_chart(self):
        cvt = CVTTessellation(Input=octagon_source(), NumberOfSites=40,  # noqa: F821
                              MaximumNumberOfIterations=80)
        cvt.UpdatePipeline()
        chart = CreateView("XYChartView")
        line = Show(OutputPort(cvt, 2), chart)
        self.assertEqual(line.GetXMLName(), "XYChartRepresentation")
        line.UseIndexForXAxis = 0
        line.XArrayName = "Iteration"
        line.SeriesVisibility = ["Energy", "GradientNorm"]
        chart.LeftAxisLogScale = 1
        series = line.GetProperty("SeriesVisibility").SMProperty.GetDomain("array_list")
        names = [series.GetString(i) for i in range(series.GetNumberOfStrings())]
        for name in ("Energy", "GradientNorm", "Evaluations", "Seconds"):
            self.assertIn(name, names)
        if os.environ.get("DISPLAY"):
            png = os.path.join(OUTPUT, "history_chart.png")
            Render(chart)
            SaveScreenshot(png, chart, ImageResolution=[800, 500])
            self.assertGreater(os.path.getsize(png), 5000)
        Delete(line)
        Delete(chart)


class PluginRemeshTest(unittest.TestCase):
    def test_domains_of_the_properties(self):
        remesh = CVTRemesh(Input=Sphere())  # noqa: F821 (from the plugin)
        self.assertEqual(remesh.GetProperty("Method").Available, ["Lloyd", "L-BFGS"])
        self.assertEqual(remesh.Method, "L-BFGS")
        self.assertEqual(remesh.NumberOfSites, 1000)
        self.assertEqual(remesh.MaximumNumberOfIterations, 100)
        self.assertAlmostEqual(remesh.RelativeGradientTolerance, 1e-3)
        self.assertEqual(remesh.UseInputVerticesAsSites, 0)
        self.assertEqual(remesh.CornerAngle, 45)
        self.assertEqual(remesh.DensityArray, "None")
        Delete(remesh)

    def test_sphere(self):
        n = 80
        sphere = Sphere(ThetaResolution=24, PhiResolution=16)
        remesh = CVTRemesh(Input=sphere, NumberOfSites=n, RandomSeed=3,  # noqa: F821
                           MaximumNumberOfIterations=40)
        remesh.UpdatePipeline()
        mesh = servermanager.Fetch(remesh, idx=0)
        cells = servermanager.Fetch(remesh, idx=1)
        history = servermanager.Fetch(remesh, idx=2)
        self.assertEqual(mesh.GetNumberOfPoints(), n)  # one vertex per site
        self.assertGreater(mesh.GetNumberOfPolys(), n)
        mass = mesh.GetPointData().GetArray("Mass")
        self.assertEqual(mass.GetNumberOfTuples(), n)
        area = vtkMassProperties()
        area.SetInputData(servermanager.Fetch(sphere))
        area.Update()
        # The sites' restricted Voronoi cells partition the surface.
        self.assertAlmostEqual(total(mass), area.GetSurfaceArea(), delta=1e-9 * area.GetSurfaceArea())
        for name in ("Energy", "GradientNorm", "Iterations", "Evaluations"):
            self.assertEqual(mesh.GetFieldData().GetArray(name).GetNumberOfTuples(), 1, name)
        self.assertIsNotNone(mesh.GetFieldData().GetAbstractArray("MeshReport"))
        site_ids = cells.GetCellData().GetArray("SiteId")
        self.assertEqual({int(site_ids.GetValue(i)) for i in range(site_ids.GetNumberOfTuples())},
                         set(range(n)))
        for name, components in (("Mass", 1), ("Centroid", 3), ("Energy", 1)):
            self.assertEqual(cells.GetCellData().GetArray(name).GetNumberOfComponents(), components)
            self.assertEqual(cells.GetCellData().GetArray(name).GetNumberOfTuples(),
                             cells.GetNumberOfCells())
        self.assertEqual([history.GetColumnName(c) for c in range(history.GetNumberOfColumns())],
                         ["Iteration", "Energy", "GradientNorm", "Evaluations", "Seconds"])
        iterations = int(mesh.GetFieldData().GetArray("Iterations").GetValue(0))
        self.assertGreaterEqual(history.GetNumberOfRows(), iterations + 1)
        Delete(remesh)
        Delete(sphere)


if __name__ == "__main__":
    result = unittest.main(argv=[sys.argv[0], "-v"], exit=False).result
    sys.exit(0 if result.wasSuccessful() else 1)
