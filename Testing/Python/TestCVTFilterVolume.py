"""vtkCVTFilter on a volume from /usr/bin/python3: a closed icosahedron
surface (vtkPlatonicSolidSource) gives a vtkUnstructuredGrid of
VTK_POLYHEDRON cells that vtkCellValidator accepts, whose volumes add up to
the solid's (vtkMassProperties, independent of vtkCVT) and survive a .vtu
round trip; P-L-BFGS lowers the energy; an open surface is an error with
empty outputs. In an axis-aligned cube the cells are convex by a direct
check, and vtkCellValidator accepts all of them once the grid is turned
rigidly: VTK 9.1's vtkPolyhedron::IsConvex (Devillers et al.'s seam count
relative to the z axis) misjudges some convex cells whose faces are
horizontal or vertical."""
import unittest

import vtkcvt
from vtkmodules.vtkCommonCore import VTK_STRING, vtkCommand, vtkIdList
from vtkmodules.vtkCommonDataModel import VTK_POLYHEDRON, vtkPolyData, vtkUnstructuredGrid
from vtkmodules.vtkCommonTransforms import vtkTransform
from vtkmodules.vtkFiltersCore import vtkMassProperties
from vtkmodules.vtkFiltersCore import vtkTriangleFilter
from vtkmodules.vtkFiltersGeneral import (vtkCellValidator, vtkTransformFilter,
                                          vtkTransformPolyDataFilter)
from vtkmodules.vtkFiltersSources import vtkCubeSource, vtkPlatonicSolidSource
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader, vtkXMLUnstructuredGridWriter


def icosahedron():
    """A closed, convex triangle surface, turned out of axis alignment."""
    source = vtkPlatonicSolidSource()
    source.SetSolidTypeToIcosahedron()
    turn = vtkTransform()
    turn.RotateWXYZ(23.0, 0.3, 0.5, 0.8)
    turn.Scale(2.0, 1.5, 1.2)
    moved = vtkTransformPolyDataFilter()
    moved.SetInputConnection(source.GetOutputPort())
    moved.SetTransform(turn)
    moved.Update()
    return moved.GetOutput()


class ErrorCatcher:
    """Collects the ErrorEvent messages of the observed objects."""

    CallDataType = VTK_STRING

    def __init__(self, *objects):
        self.messages = []
        for o in objects:
            o.AddObserver(vtkCommand.ErrorEvent, self)

    def __call__(self, caller, event, message=None):
        self.messages.append(str(message))


def polyhedron_volume(grid, cell):
    """Divergence theorem over the face stream (faces oriented outward)."""
    ids = vtkIdList()
    grid.GetFaceStream(cell, ids)
    stream = [ids.GetId(k) for k in range(ids.GetNumberOfIds())]
    volume, k = 0.0, 1
    for _ in range(stream[0]):
        count = stream[k]
        face = [grid.GetPoint(p) for p in stream[k + 1:k + 1 + count]]
        k += 1 + count
        a = face[0]
        for b, c in zip(face[1:-1], face[2:]):
            volume += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                       + a[2] * (b[0] * c[1] - b[1] * c[0]))
    return volume / 6.0


def faces_of(grid, cell):
    ids = vtkIdList()
    grid.GetFaceStream(cell, ids)
    stream = [ids.GetId(k) for k in range(ids.GetNumberOfIds())]
    faces, k = [], 1
    for _ in range(stream[0]):
        count = stream[k]
        faces.append([grid.GetPoint(p) for p in stream[k + 1:k + 1 + count]])
        k += 1 + count
    return faces


def convexity_defect(grid, cell):
    """Largest distance of a vertex of the cell outside the plane of one of
    its faces (Newell normals, outward faces), and of a face vertex off
    its face's plane: both rounding for a convex polyhedron."""
    faces = faces_of(grid, cell)
    points = [p for face in faces for p in face]
    worst = 0.0
    for face in faces:
        n = [0.0, 0.0, 0.0]
        for a, b in zip(face, face[1:] + face[:1]):
            n[0] += (a[1] - b[1]) * (a[2] + b[2])
            n[1] += (a[2] - b[2]) * (a[0] + b[0])
            n[2] += (a[0] - b[0]) * (a[1] + b[1])
        length = sum(x * x for x in n) ** 0.5
        n = [x / length for x in n]
        offset = sum(n[i] * sum(p[i] for p in face) / len(face) for i in range(3))
        worst = max(worst, max(sum(n[i] * p[i] for i in range(3)) - offset for p in points))
        worst = max(worst, max(abs(sum(n[i] * p[i] for i in range(3)) - offset) for p in face))
    return worst


def validity_states(grid):
    validator = vtkCellValidator()
    validator.SetInputData(grid)
    validator.Update()
    states = validator.GetOutput().GetCellData().GetArray("ValidityState")
    return [int(states.GetValue(c)) for c in range(grid.GetNumberOfCells())]


class CVTFilterVolumeTest(unittest.TestCase):
    def test_axis_aligned_cube(self):
        source = vtkCubeSource()  # [-0.5, 0.5]^3; kept referenced while the pipeline runs
        cube = vtkTriangleFilter()
        cube.SetInputConnection(source.GetOutputPort())
        cvt = vtkcvt.vtkCVTFilter()
        cvt.SetInputConnection(cube.GetOutputPort())
        cvt.SetNumberOfSites(60)
        cvt.SetRandomSeed(1)
        cvt.SetMaximumNumberOfIterations(100)
        cvt.Update()
        cells = cvt.GetOutputDataObject(0)
        n = cells.GetNumberOfCells()
        self.assertEqual(n, 60)
        for c in range(n):
            self.assertLess(convexity_defect(cells, c), 1e-12, "cell %d" % c)
        self.assertAlmostEqual(sum(polyhedron_volume(cells, c) for c in range(n)), 1.0, delta=1e-12)
        turn = vtkTransform()
        turn.RotateWXYZ(17.0, 0.4, 0.7, 0.2)
        turned = vtkTransformFilter()
        turned.SetInputData(cells)
        turned.SetTransform(turn)
        turned.Update()
        self.assertEqual(validity_states(turned.GetOutput()), [0] * n)


    def test_icosahedron(self):
        domain = icosahedron()
        mass_properties = vtkMassProperties()
        mass_properties.SetInputData(domain)
        mass_properties.Update()
        volume = mass_properties.GetVolume()

        n = 80
        cvt = vtkcvt.vtkCVTFilter()
        cvt.SetInputData(domain)
        cvt.SetNumberOfSites(n)
        cvt.SetRandomSeed(5)
        cvt.SetMethodToPLBFGS()
        cvt.SetMaximumNumberOfIterations(30)
        errors = ErrorCatcher(cvt, cvt.GetExecutive())
        cvt.Update()
        self.assertEqual(errors.messages, [])

        cells = cvt.GetOutputDataObject(0)
        self.assertIsInstance(cells, vtkUnstructuredGrid)
        self.assertEqual(cells.GetNumberOfCells(), n)  # convex: one polyhedron per site
        self.assertTrue(all(cells.GetCellType(c) == VTK_POLYHEDRON for c in range(n)))
        cd = cells.GetCellData()
        for name, components in (("SiteId", 1), ("Mass", 1), ("Centroid", 3), ("Energy", 1)):
            self.assertIsNotNone(cd.GetArray(name), name)
            self.assertEqual(cd.GetArray(name).GetNumberOfComponents(), components, name)
        self.assertEqual({int(cd.GetArray("SiteId").GetValue(c)) for c in range(n)}, set(range(n)))
        volumes = [polyhedron_volume(cells, c) for c in range(n)]
        for c in range(n):
            self.assertAlmostEqual(volumes[c], cd.GetArray("Mass").GetValue(c), delta=1e-10 * volume)
        self.assertAlmostEqual(sum(volumes), volume, delta=1e-9 * volume)

        self.assertEqual(validity_states(cells), [0] * n)

        history = cvt.GetHistoryOutput()
        first = history.GetValueByName(0, "Energy").ToDouble()
        last = history.GetValueByName(history.GetNumberOfRows() - 1, "Energy").ToDouble()
        self.assertLess(last, first)
        self.assertEqual(cvt.GetSitesOutput().GetNumberOfPoints(), n)

        writer = vtkXMLUnstructuredGridWriter()
        writer.SetInputData(cells)
        writer.WriteToOutputStringOn()
        self.assertEqual(writer.Write(), 1)
        reader = vtkXMLUnstructuredGridReader()
        reader.ReadFromInputStringOn()
        reader.SetInputString(writer.GetOutputString())
        reader.Update()
        back = reader.GetOutput()
        self.assertEqual(back.GetNumberOfCells(), n)
        for c in range(n):
            self.assertEqual(back.GetCellType(c), VTK_POLYHEDRON)
            self.assertAlmostEqual(polyhedron_volume(back, c), volumes[c], delta=1e-14 * volume)

    def test_open_surface_is_an_error(self):
        closed = icosahedron()
        polys = closed.GetPolys()
        ids = vtkIdList()
        open_surface = vtkPolyData()
        open_surface.SetPoints(closed.GetPoints())
        open_surface.AllocateEstimate(20, 3)
        polys.InitTraversal()
        for k in range(closed.GetNumberOfPolys()):
            polys.GetNextCell(ids)
            if k > 0:  # drop one triangle
                open_surface.InsertNextCell(5, ids)  # VTK_TRIANGLE
        cvt = vtkcvt.vtkCVTFilter()
        cvt.SetInputData(open_surface)
        cvt.SetNumberOfSites(10)
        errors = ErrorCatcher(cvt, cvt.GetExecutive())
        cvt.Update()
        self.assertTrue(any("closed" in m for m in errors.messages), errors.messages)
        self.assertEqual(cvt.GetOutputDataObject(0).GetNumberOfCells(), 0)
        self.assertEqual(cvt.GetSitesOutput().GetNumberOfPoints(), 0)
        self.assertEqual(cvt.GetHistoryOutput().GetNumberOfRows(), 0)


if __name__ == "__main__":
    unittest.main()
