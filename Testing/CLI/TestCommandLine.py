"""The command-line tool `cvt`: its help, successful runs on every input
format, what it writes, and bad input (missing, unreadable and malformed
files, bad options, a failing computation, an unwritable output), each with
its documented exit status and a message that names the problem.

    /usr/bin/python3 TestCommandLine.py CVT DATA_DIR OUTPUT_DIR

Exit statuses (cvt --help): 0 done, 1 computation or writing failed, 2 bad
command line or input file.
"""
import csv
import math
import os
import subprocess
import sys
import unittest

from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkIdList, vtkPoints, vtkUnsignedCharArray
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkImageData, vtkPolyData
from vtkmodules.vtkFiltersCore import vtkMassProperties
from vtkmodules.vtkIOGeometry import vtkOBJWriter, vtkSTLWriter
from vtkmodules.vtkIOImage import vtkMetaImageWriter
from vtkmodules.vtkIOLegacy import (vtkPolyDataWriter, vtkStructuredPointsWriter,
                                    vtkUnstructuredGridWriter)
from vtkmodules.vtkIOPLY import vtkPLYWriter
from vtkmodules.vtkCommonDataModel import (VTK_LINE, VTK_POLYHEDRON, VTK_TETRA, VTK_TRIANGLE,
                                           VTK_VERTEX, vtkUnstructuredGrid)
from vtkmodules.vtkIOXML import (vtkXMLImageDataWriter, vtkXMLPolyDataReader,
                                 vtkXMLPolyDataWriter, vtkXMLUnstructuredGridReader)

CVT, DATA, OUT = sys.argv[1], sys.argv[2], sys.argv[3]
os.makedirs(OUT, exist_ok=True)
OCTAGON_AREA = 8.0 * math.sqrt(2.0)


def run(*args):
    return subprocess.run([CVT, *args], capture_output=True, text=True, timeout=120)


def path(name):
    return os.path.join(OUT, name)


def octagon(radius=2.0):
    points = vtkPoints()
    points.SetDataTypeToDouble()
    polys = vtkCellArray()
    polys.InsertNextCell(8)
    for k in range(8):
        a = k * math.pi / 4
        polys.InsertCellPoint(points.InsertNextPoint(radius * math.cos(a), radius * math.sin(a), 0))
    pd = vtkPolyData()
    pd.SetPoints(points)
    pd.SetPolys(polys)
    return pd


def triangles_polydata(points, triangles):
    """A vtkPolyData of the given vtkPoints and vertex-index triples."""
    polys = vtkCellArray()
    for tri in triangles:
        polys.InsertNextCell(3)
        for v in tri:
            polys.InsertCellPoint(v)
    pd = vtkPolyData()
    pd.SetPoints(points)
    pd.SetPolys(polys)
    return pd


def box_surface():
    """The closed surface of [0,2]x[0,1]x[0,1]: 12 outward triangles."""
    points = vtkPoints()
    points.SetDataTypeToDouble()
    for k in range(8):
        points.InsertNextPoint(2.0 * (k & 1), (k >> 1) & 1, (k >> 2) & 1)
    quads = ((0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5))
    return triangles_polydata(points, [t for q in quads
                                       for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))])


def unit_square_triangles(n=2):
    """[0,1]^2 as 2 n^2 triangles, with the point array rho = 1 + y."""
    points = vtkPoints()
    points.SetDataTypeToDouble()
    rho = vtkDoubleArray()
    rho.SetName("rho")
    for j in range(n + 1):
        for i in range(n + 1):
            points.InsertNextPoint(i / n, j / n, 0.0)
            rho.InsertNextValue(1.0 + j / n)
    triangles = []
    for j in range(n):
        for i in range(n):
            a = j * (n + 1) + i
            triangles += [(a, a + 1, a + n + 2), (a, a + n + 2, a + n + 1)]
    pd = triangles_polydata(points, triangles)
    pd.GetPointData().AddArray(rho)
    return pd


def write(writer_class, data, name):
    writer = writer_class()
    writer.SetInputData(data)
    writer.SetFileName(path(name))
    writer.Write()
    return path(name)


def read_off_triangles(off):
    """A triangle-only .off file as vtkPolyData (an independent reader)."""
    with open(off) as f:
        words = [w for line in f for w in line.split("#")[0].split()]
    nv, nf = int(words[1]), int(words[2])
    points = vtkPoints()
    points.SetDataTypeToDouble()
    for i in range(nv):
        points.InsertNextPoint(*(float(w) for w in words[4 + 3 * i:7 + 3 * i]))
    polys = vtkCellArray()
    at = 4 + 3 * nv
    for _ in range(nf):
        k = int(words[at])
        polys.InsertNextCell(k)
        for w in words[at + 1:at + 1 + k]:
            polys.InsertCellPoint(int(w))
        at += 1 + k
    pd = vtkPolyData()
    pd.SetPoints(points)
    pd.SetPolys(polys)
    return pd


def read_cells(name):
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(path(name))
    reader.Update()
    return reader.GetOutput()


def mass_sum(cells):
    mass = cells.GetCellData().GetArray("Mass")
    return sum(mass.GetValue(i) for i in range(mass.GetNumberOfTuples()))


def site_count(cells):
    ids = cells.GetCellData().GetArray("SiteId")
    return len({int(ids.GetValue(i)) for i in range(ids.GetNumberOfTuples())})


class Help(unittest.TestCase):
    def test_general_help(self):
        for flag in ("--help", "-h", "help"):
            r = run(flag)
            self.assertEqual(r.returncode, 0, r.stderr)
            for words in ("Usage:", "cvt polygon", "cvt volume", "cvt surface", "--sites",
                          "--method", "--tolerance", "--output", ".off", "Exit status"):
                self.assertIn(words, r.stdout)

    def test_command_help(self):
        for command in ("polygon", "volume", "surface"):
            r = run(command, "--help")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("Usage: cvt " + command, r.stdout)
            self.assertIn("Example:", r.stdout)
            # Each command lists the options it takes, and only those.
            second_order = ("plbfgs", "newton", "--hessian-period", "--no-stability",
                            "--sites-output", "--tolerance-mode")
            surface_only = ("--corner-angle", "--feature-angle", "--voronoi-output",
                            "--relative-tolerance")
            for option in second_order:
                (self.assertNotIn if command == "surface" else self.assertIn)(option, r.stdout)
            for option in surface_only:
                (self.assertIn if command == "surface" else self.assertNotIn)(option, r.stdout)


class Runs(unittest.TestCase):
    def test_polygon_vtp_with_all_outputs(self):
        domain = write(vtkXMLPolyDataWriter, octagon(), "octagon.vtp")
        r = run("polygon", "-n", "150", "--seed", "3", "-o", path("octagon_cells.vtp"),
                "--sites-output", path("octagon_sites.vtp"), "--history", path("octagon.csv"),
                domain)
        self.assertEqual(r.returncode, 0, r.stderr)
        # The progress (not a terminal here: a line per tenth of the way).
        self.assertIn("iteration", r.stderr)
        self.assertIn("|grad F|", r.stderr)
        self.assertIn("F =", r.stderr)
        self.assertIn("gradient tolerance", r.stdout)  # the summary's stop reason
        cells = read_cells("octagon_cells.vtp")
        self.assertEqual(site_count(cells), 150)
        self.assertAlmostEqual(mass_sum(cells), OCTAGON_AREA, delta=1e-9 * OCTAGON_AREA)
        iterations = int(cells.GetFieldData().GetArray("Iterations").GetValue(0))
        self.assertEqual(read_cells("octagon_sites.vtp").GetNumberOfPoints(), 150)
        with open(path("octagon.csv")) as f:
            rows = list(csv.reader(f))
        self.assertEqual(rows[0], ["Iteration", "Energy", "GradientNorm", "Evaluations", "Seconds"])
        self.assertEqual(len(rows) - 1, iterations + 1)
        # |grad F| reached the default tolerance, scaled from [-1,1]^2 (M L = 8)
        # to the octagon (M L = A sqrt(A)), and the summary states that bound.
        bound = 1e-7 * OCTAGON_AREA * math.sqrt(OCTAGON_AREA) / 8.0
        self.assertLessEqual(float(rows[-1][2]), bound)
        said = [line.split() for line in r.stdout.splitlines() if line.split()[:1] == ["tolerance"]]
        self.assertEqual(len(said), 1, r.stdout)
        self.assertAlmostEqual(float(said[0][1]), bound, delta=1e-6 * bound)
        self.assertIn("(scaled:", said[0])

    def test_tolerance_is_scale_free(self):
        """The octagon in units 1024 times smaller and larger, same seed:
        the default rule runs the same iterations to the same cells (powers
        of two change the units exactly, random sites included; by 1e3 the
        octagon's equally good triangulations can tie-break otherwise and
        the random sites differ); the absolute rule stops at once in the
        small units and runs out of iterations in the large."""
        runs = {}
        for scale in (1.0 / 1024, 1.0, 1024.0):
            domain = write(vtkXMLPolyDataWriter, octagon(2.0 * scale), "octagon_%g.vtp" % scale)
            for mode in ("scaled", "absolute"):
                r = run("polygon", "-q", "-n", "60", "-s", "4", "-i", "300", "--no-stability",
                        "--tolerance-mode", mode, "-o", path("scale_%g.vtp" % scale), domain)
                self.assertEqual(r.returncode, 0, r.stderr)
                fd = read_cells("scale_%g.vtp" % scale).GetFieldData()
                runs[scale, mode] = (int(fd.GetArray("Iterations").GetValue(0)),
                                     fd.GetAbstractArray("StopReason").GetValue(0),
                                     fd.GetArray("Energy").GetValue(0) / scale ** 4)
        reference = runs[1.0, "scaled"]
        self.assertEqual(reference[1], "gradient tolerance reached")
        self.assertGreater(reference[0], 10)
        self.assertEqual(runs[1.0 / 1024, "scaled"], reference)
        self.assertEqual(runs[1024.0, "scaled"], reference)
        self.assertEqual(runs[1.0 / 1024, "absolute"][0], 0)
        self.assertEqual(runs[1024.0, "absolute"][:2], (300, "maximum number of iterations reached"))

    def test_same_seed_same_result(self):
        domain = write(vtkXMLPolyDataWriter, octagon(), "octagon_seed.vtp")
        energies = []
        for k in range(2):
            r = run("polygon", "-q", "-n", "40", "-s", "9", "-o", path("seed%d.vtp" % k), domain)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertEqual(r.stderr, "")  # --quiet: no progress bar
            energies.append(read_cells("seed%d.vtp" % k).GetFieldData().GetArray("Energy").GetValue(0))
        self.assertEqual(energies[0], energies[1])

    def test_every_input_format(self):
        square = unit_square_triangles()
        files = [write(vtkSTLWriter, square, "square.stl"), write(vtkPLYWriter, square, "square.ply"),
                 write(vtkOBJWriter, square, "square.obj"), write(vtkPolyDataWriter, square, "square.vtk")]
        off = path("square.off")
        with open(off, "w") as f:
            f.write("OFF\n# the unit square as two triangles\n4 2 0\n"
                    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n")
        files.append(off)
        for domain in files:
            out = os.path.basename(domain).replace(".", "_") + "_cells.vtp"
            r = run("polygon", "-q", "-n", "20", "-m", "lloyd", "-i", "30", "-o", path(out), domain)
            self.assertEqual(r.returncode, 0, domain + ": " + r.stderr)
            cells = read_cells(out)
            self.assertEqual(site_count(cells), 20, domain)
            self.assertAlmostEqual(mass_sum(cells), 1.0, delta=1e-9, msg=domain)
            self.assertIn("maximum", r.stdout)  # Lloyd's 30 iterations ran out

    def test_second_order_methods(self):
        domain = write(vtkXMLPolyDataWriter, octagon(), "octagon_second.vtp")
        for args in (("-m", "plbfgs", "--hessian-period", "10"), ("-m", "newton"),
                     ("-m", "lloyd-newton", "--switch-tolerance", "1e-4")):
            r = run("polygon", "-q", "-n", "60", "-o", path("second.vtp"), *args, domain)
            self.assertIn(r.returncode, (0,), " ".join(args) + ": " + r.stderr)
            self.assertIn("stable", r.stdout)  # the stability test ran
            self.assertAlmostEqual(mass_sum(read_cells("second.vtp")), OCTAGON_AREA,
                                   delta=1e-9 * OCTAGON_AREA)
        r = run("polygon", "-q", "-n", "60", "--no-stability", "-o", path("second.vtp"), domain)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertNotIn("stable", r.stdout)

    def test_volume_stability_limit(self):
        # Above 4000 sites a volume's stability test is skipped, and said so;
        # --stability asks for it (here below the limit: it runs).
        box = write(vtkXMLPolyDataWriter, box_surface(), "box_stability.vtp")
        r = run("volume", "-q", "-n", "4001", "-i", "1", "-o", path("box_big.vtu"), box)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("stable        not tested (4001 sites", r.stdout)
        r = run("volume", "-q", "-n", "40", "-i", "5", "--stability", "-o", path("box_small.vtu"), box)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("smallest Hessian eigenvalue", r.stdout)
        self.assertNotIn("not tested", r.stdout)

    def test_density_array(self):
        domain = write(vtkXMLPolyDataWriter, unit_square_triangles(3), "square_rho.vtp")
        r = run("polygon", "-q", "-n", "25", "--density-array", "rho", "-o", path("rho_cells.vtp"),
                domain)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertAlmostEqual(mass_sum(read_cells("rho_cells.vtp")), 1.5, delta=1e-9)  # int 1 + y

    def test_volume(self):
        bunny = os.path.join(DATA, "bunny.off")  # closed, genus 0: a non-convex volume
        out = path("bunny_volume.vtu")
        r = run("volume", "-q", "-n", "50", "-i", "20", "-o", out, "--sites-output",
                path("bunny_volume_sites.vtp"), bunny)
        self.assertEqual(r.returncode, 0, r.stderr)
        reader = vtkXMLUnstructuredGridReader()
        reader.SetFileName(out)
        reader.Update()
        cells = reader.GetOutput()
        self.assertGreaterEqual(cells.GetNumberOfCells(), 50)  # one polyhedron per site piece
        self.assertEqual(cells.GetCellType(0), VTK_POLYHEDRON)
        # The cells partition the volume: their masses (rho = 1) sum to it.
        properties = vtkMassProperties()
        properties.SetInputData(read_off_triangles(bunny))
        properties.Update()
        volume = properties.GetVolume()
        mass = cells.GetCellData().GetArray("Mass")
        total = sum(mass.GetValue(i) for i in range(mass.GetNumberOfTuples()))
        self.assertAlmostEqual(total, volume, delta=1e-6 * volume)
        # A volume needs a closed surface: the bunny with a hole is refused
        # by the filter (status 1), a planar domain by the tool (status 2).
        closed = read_off_triangles(bunny)
        holed = vtkPolyData()
        holed.SetPoints(closed.GetPoints())
        polys = vtkCellArray()
        for c in range(1, closed.GetNumberOfCells()):
            polys.InsertNextCell(closed.GetCell(c))
        holed.SetPolys(polys)
        holed_file = write(vtkXMLPolyDataWriter, holed, "bunny_hole.vtp")
        r = run("volume", "-q", "-n", "10", "-o", path("hole.vtu"), holed_file)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("closed", r.stderr)
        # A tetrahedral mesh in a legacy .vtk file: the unit cube as 5 tets.
        cube = vtkUnstructuredGrid()
        corners = vtkPoints()
        for k in range(8):
            corners.InsertNextPoint(k & 1, (k >> 1) & 1, (k >> 2) & 1)
        cube.SetPoints(corners)
        for tet in ((0, 1, 2, 4), (1, 3, 2, 7), (1, 4, 5, 7), (2, 4, 7, 6), (1, 2, 4, 7)):
            cube.InsertNextCell(VTK_TETRA, 4, tet)
        tets = write(vtkUnstructuredGridWriter, cube, "cube_tets.vtk")
        r = run("volume", "-q", "-n", "20", "-i", "10", "-o", path("cube_tets.vtu"), tets)
        self.assertEqual(r.returncode, 0, r.stderr)
        reader.SetFileName(path("cube_tets.vtu"))
        reader.Update()
        mass = reader.GetOutput().GetCellData().GetArray("Mass")
        self.assertAlmostEqual(sum(mass.GetValue(i) for i in range(mass.GetNumberOfTuples())), 1.0,
                               delta=1e-9)
        square = write(vtkXMLPolyDataWriter, unit_square_triangles(2), "square_volume.vtp")
        r = run("volume", "-q", "-n", "10", "-o", path("square.vtu"), square)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("cvt polygon", r.stderr)

    def test_surface_remesh(self):
        bunny = os.path.join(DATA, "bunny.off")  # closed, genus 0
        r = run("surface", "-n", "60", "-s", "2", "-o", path("bunny_remesh.vtp"),
                "--voronoi-output", path("bunny_voronoi.vtp"), "--history", path("bunny.csv"), bunny)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("|grad F|", r.stderr)  # the progress
        remesh = read_cells("bunny_remesh.vtp")
        self.assertEqual(remesh.GetNumberOfPoints(), 60)  # one vertex per site
        self.assertGreater(remesh.GetNumberOfPolys(), 60)
        self.assertIn("triangles", remesh.GetFieldData().GetAbstractArray("MeshReport").GetValue(0))
        # The sites' cells partition the surface: their masses sum to its area.
        mass = remesh.GetPointData().GetArray("Mass")
        area = vtkMassProperties()
        area.SetInputData(read_off_triangles(bunny))
        area.Update()
        self.assertAlmostEqual(sum(mass.GetValue(i) for i in range(60)), area.GetSurfaceArea(),
                               delta=1e-9 * area.GetSurfaceArea())
        self.assertEqual(site_count(read_cells("bunny_voronoi.vtp")), 60)
        with open(path("bunny.csv")) as f:
            self.assertGreater(len(f.readlines()), 2)
        for args, words in ((("-m", "newton"), "lbfgs or lloyd"),
                            (("--sites-output", path("s.vtp")), "remesh's vertices are the sites"),
                            (("--corner-angle", "400"), "between 0 and 360"),
                            (("--feature-angle", "200"), "between 0 and 180"),
                            (("--feature-angle", "nan"), "wants a number")):
            r = run("surface", *args, bunny)
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn(words, r.stderr)


    def test_surface_feature_lines(self):
        # The cube [-1, 1]^3 (libcgal-demo's cube.off): its 12 edges are
        # feature lines at the default angle, so every remesh triangle lies in
        # a face; with --feature-angle 0 some cut across an edge.
        cube = path("cube.off")
        with open(cube, "w") as f:
            f.write("OFF\n8 12 0\n-1 -1 -1\n-1 1 -1\n1 1 -1\n1 -1 -1\n-1 -1 1\n-1 1 1\n1 1 1\n"
                    "1 -1 1\n3 0 1 3\n3 3 1 2\n3 0 4 1\n3 1 4 5\n3 3 2 7\n3 7 2 6\n3 4 0 3\n"
                    "3 7 4 3\n3 6 4 7\n3 6 5 4\n3 1 5 6\n3 2 1 6\n")

        def triangles_off_the_faces(remesh):
            points = remesh.GetPoints()
            ids = vtkIdList()
            off = 0
            polys = remesh.GetPolys()
            polys.InitTraversal()
            while polys.GetNextCell(ids):
                p = [points.GetPoint(ids.GetId(k)) for k in range(3)]
                off += not any(all(abs(q[axis] - side) < 1e-12 for q in p)
                               for axis in range(3) for side in (-1.0, 1.0))
            return off

        for angle, lines in ((None, 12), ("0", 0)):
            extra = ("--feature-angle", angle) if angle else ()
            r = run("surface", "-n", "300", "-i", "30", *extra, "-o", path("cube_remesh.vtp"), cube)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("%d feature lines" % lines, r.stdout)
            remesh = read_cells("cube_remesh.vtp")
            self.assertEqual(remesh.GetNumberOfPoints(), 300)
            self.assertEqual(remesh.GetFieldData().GetArray("FeatureLines").GetValue(0), lines)
            if lines:
                self.assertEqual(remesh.GetFieldData().GetArray("FixedSites").GetValue(0), 8)
                self.assertEqual(triangles_off_the_faces(remesh), 0)
            else:
                self.assertGreater(triangles_off_the_faces(remesh), 0)


def read_grid(name):
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(path(name))
    reader.Update()
    return reader.GetOutput()


# The unit cube as 5 tetrahedra on corners k = (x, y, z) = (k & 1, k >> 1 & 1, k >> 2 & 1).
CUBE_TETS = ((0, 1, 2, 4), (1, 3, 2, 7), (1, 4, 5, 7), (2, 4, 7, 6), (1, 2, 4, 7))


class MeshGeneratorFiles(unittest.TestCase):
    """Meshes as Gmsh writes them: its .msh format (ASCII 2.2 and 4.1) and
    its legacy .vtk export, which list corner points, boundary lines and
    boundary triangles beside the triangles or tetrahedra of the domain."""

    def cube_msh41(self, name):
        # Gmsh's layout: $Entities (skipped), nodes in blocks with sparse
        # tags, elements in blocks per entity and type (points, a line, a
        # boundary triangle, then the tetrahedra).
        tag = lambda k: 10 + 3 * k
        lines = ["$MeshFormat", "4.1 0 8", "$EndMeshFormat",
                 "$Entities", "1 0 0 1", "1 0 0 0 0", "1 0 0 0 1 1 1 0 0", "$EndEntities",
                 "$Nodes", "2 8 10 31", "0 1 0 3"] + [str(tag(k)) for k in range(3)] + \
                ["%d %d %d" % (k & 1, k >> 1 & 1, k >> 2 & 1) for k in range(3)] + \
                ["3 1 0 5"] + [str(tag(k)) for k in range(3, 8)] + \
                ["%d %d %d" % (k & 1, k >> 1 & 1, k >> 2 & 1) for k in range(3, 8)] + \
                ["$EndNodes", "$Elements", "4 9 1 9",
                 "0 1 15 2", "1 %d" % tag(0), "2 %d" % tag(1),
                 "1 1 1 1", "3 %d %d" % (tag(0), tag(1)),
                 "2 1 2 1", "4 %d %d %d" % (tag(0), tag(1), tag(2)),
                 "3 1 4 5"] + ["%d %s" % (5 + i, " ".join(str(tag(k)) for k in t))
                               for i, t in enumerate(CUBE_TETS)] + ["$EndElements"]
        with open(path(name), "w") as f:
            f.write("\n".join(lines) + "\n")
        return path(name)

    def test_msh41_tetrahedra(self):
        cube = self.cube_msh41("cube41.msh")
        r = run("volume", "-q", "-n", "20", "-i", "10", "-o", path("cube41.vtu"), cube)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertAlmostEqual(mass_sum(read_grid("cube41.vtu")), 1.0, delta=1e-9)

    def test_msh22_planar_triangles(self):
        # The unit square: 2 triangles, its 4 sides as lines, a physical name.
        square = path("square22.msh")
        with open(square, "w") as f:
            f.write("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n"
                    "$PhysicalNames\n1\n2 1 \"plate\"\n$EndPhysicalNames\n"
                    "$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n$EndNodes\n"
                    "$Elements\n6\n1 1 2 0 1 1 2\n2 1 2 0 2 2 3\n3 1 2 0 3 3 4\n"
                    "4 1 2 0 4 4 1\n5 2 2 1 1 1 2 3\n6 2 2 1 1 1 3 4\n$EndElements\n")
        r = run("polygon", "-q", "-n", "12", "-i", "20", "-o", path("square22.vtp"), square)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertAlmostEqual(mass_sum(read_cells("square22.vtp")), 1.0, delta=1e-12)

    def test_msh22_hexahedron(self):
        # Gmsh orders a hexahedron's nodes as VTK does; it is cut into tetrahedra.
        cube = path("hex22.msh")
        with open(cube, "w") as f:
            f.write("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n8\n" +
                    "".join("%d %d %d %d\n" % (k + 1, k & 1, k >> 1 & 1, k >> 2 & 1)
                            for k in range(8)) +
                    "$EndNodes\n$Elements\n1\n1 5 2 0 1 1 2 4 3 5 6 8 7\n$EndElements\n")
        r = run("volume", "-q", "-n", "20", "-i", "10", "-o", path("hex22.vtu"), cube)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertAlmostEqual(mass_sum(read_grid("hex22.vtu")), 1.0, delta=1e-9)

    def test_vtk_export_with_boundary_cells(self):
        # Gmsh's .vtk export: points, lines and triangles before the tetrahedra.
        grid = vtkUnstructuredGrid()
        corners = vtkPoints()
        for k in range(8):
            corners.InsertNextPoint(k & 1, (k >> 1) & 1, (k >> 2) & 1)
        grid.SetPoints(corners)
        grid.InsertNextCell(VTK_VERTEX, 1, (0,))
        grid.InsertNextCell(VTK_LINE, 2, (0, 1))
        grid.InsertNextCell(VTK_TRIANGLE, 3, (0, 1, 2))
        for tet in CUBE_TETS:
            grid.InsertNextCell(VTK_TETRA, 4, tet)
        tets = write(vtkUnstructuredGridWriter, grid, "gmsh_like_cube.vtk")
        r = run("volume", "-q", "-n", "20", "-i", "10", "-o", path("gmsh_like_cube.vtu"), tets)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertAlmostEqual(mass_sum(read_grid("gmsh_like_cube.vtu")), 1.0, delta=1e-9)
        # The planar analogue: the unit square's triangles with its sides as lines.
        square = vtkUnstructuredGrid()
        square.SetPoints(corners)
        for line in ((0, 1), (1, 3), (3, 2), (2, 0)):
            square.InsertNextCell(VTK_LINE, 2, line)
        for tri in ((0, 1, 3), (0, 3, 2)):
            square.InsertNextCell(VTK_TRIANGLE, 3, tri)
        plate = write(vtkUnstructuredGridWriter, square, "gmsh_like_square.vtk")
        r = run("polygon", "-q", "-n", "12", "-i", "20", "-o", path("gmsh_like_square.vtp"), plate)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertAlmostEqual(mass_sum(read_cells("gmsh_like_square.vtp")), 1.0, delta=1e-12)

    def test_unreadable_msh(self):
        def msh(name, text):
            with open(path(name), "w") as f:
                f.write(text)
            return path(name)
        fmt = "$MeshFormat\n%s\n$EndMeshFormat\n"
        nodes = "$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n"
        cases = [
            (msh("binary.msh", fmt % "4.1 1 8"), "binary .msh"),
            (msh("v40.msh", fmt % "4 0 8"), "version 4 is not supported"),
            (msh("nota.msh", "solid cube\n"), "line 1", "not a Gmsh .msh file"),
            (msh("order2.msh", fmt % "2.2 0 8" + nodes +
                 "$Elements\n1\n1 11 0 1 2 3 4 1 2 3 4 1 2\n$EndElements\n"),
             "line 13", "element type 11 (a 10-node second-order tetrahedron)", "-order 1"),
            (msh("unknown_node.msh", fmt % "2.2 0 8" + nodes +
                 "$Elements\n1\n1 4 0 1 2 3 9\n$EndElements\n"),
             "element 1 uses node 9"),
            (msh("short_nodes.msh", fmt % "2.2 0 8" + "$Nodes\n5\n1 0 0 0\n2 1 0 0\n$EndNodes\n"),
             "line 8", "expected a node line"),
            (msh("no_elements.msh", fmt % "2.2 0 8" + nodes), "no $Elements section"),
        ]
        for file, *words in cases:
            r = run("volume", "-q", "-n", "5", "-o", path("bad.vtu"), file)
            self.assertEqual(r.returncode, 2, file + ": " + r.stdout + r.stderr)
            for w in words:
                self.assertIn(w, r.stderr, file)
            self.assertIn(os.path.basename(file), r.stderr)


class ImagesAndGrids(unittest.TestCase):
    """Images and structured grids (.vti .vtr .vts, legacy .vtk structured
    points) are read as the mesh of their cells: a one-layer image is a
    planar domain, a voxel image a volume; their scalars can be the density."""

    def image(self, dims, spacing):
        im = vtkImageData()
        im.SetDimensions(*dims)
        im.SetSpacing(spacing, spacing, spacing)
        rho = vtkUnsignedCharArray()  # rho = 1 + the x index
        rho.SetName("I")
        for k in range(dims[2]):
            for j in range(dims[1]):
                for i in range(dims[0]):
                    rho.InsertNextValue(1 + i)
        im.GetPointData().SetScalars(rho)
        return im

    def test_picture_is_planar(self):
        # 11 x 6 pixel corners at spacing 0.2: [0, 2] x [0, 1], rho = 1 + 5 x: integral 12.
        picture = write(vtkXMLImageDataWriter, self.image((11, 6, 1), 0.2), "picture.vti")
        r = run("polygon", "-q", "-n", "30", "-i", "20", "--density-array", "I", "-o",
                path("picture_cells.vtp"), picture)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertAlmostEqual(mass_sum(read_cells("picture_cells.vtp")), 12.0, delta=1e-9)

    def test_voxels_are_a_volume(self):
        # 5 x 4 x 3 voxel corners at spacing 0.5: volume 2 x 1.5 x 1 = 3.
        image = self.image((5, 4, 3), 0.5)
        for name, writer in (("voxels.vti", vtkXMLImageDataWriter),
                             ("voxels.vtk", vtkStructuredPointsWriter),
                             ("voxels.mha", vtkMetaImageWriter)):
            r = run("volume", "-q", "-n", "20", "-i", "10", "-o", path(name + ".vtu"),
                    write(writer, image, name))
            self.assertEqual(r.returncode, 0, name + ": " + r.stdout + r.stderr)
            self.assertAlmostEqual(mass_sum(read_grid(name + ".vtu")), 3.0, delta=1e-9)

    def test_line_of_samples_is_refused(self):
        line = write(vtkXMLImageDataWriter, self.image((9, 1, 1), 1.0), "line.vti")
        r = run("polygon", "-q", "-n", "5", "-o", path("line.vtp"), line)
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertIn("only 1D cells", r.stderr)


def write_shapefile(name, records, shape_type=5):
    """A .shp file (ESRI 1998): `records` are lists of rings of (x, y), or None
    for a null shape; PolygonZ (15) appends z = 1 for every point."""
    import struct
    body = b""
    for number, rings in enumerate(records, 1):
        if rings is None:
            content = struct.pack("<i", 0)
        else:
            points = [p for ring in rings for p in ring]
            xs, ys = [p[0] for p in points], [p[1] for p in points]
            content = struct.pack("<i4d2i", shape_type, min(xs), min(ys), max(xs), max(ys),
                                  len(rings), len(points))
            starts, at = [], 0
            for ring in rings:
                starts.append(at)
                at += len(ring)
            content += struct.pack("<%di" % len(rings), *starts)
            content += b"".join(struct.pack("<2d", *p) for p in points)
            if shape_type == 15:
                content += struct.pack("<2d", 1, 1) + struct.pack("<%dd" % len(points),
                                                                   *([1.0] * len(points)))
        body += struct.pack(">2i", number, len(content) // 2) + content
    header = struct.pack(">7i", 9994, 0, 0, 0, 0, 0, (100 + len(body)) // 2)
    header += struct.pack("<2i4d4d", 1000, shape_type, 0, 0, 1, 1, 0, 0, 0, 0)
    with open(path(name), "wb") as f:
        f.write(header + body)
    return path(name)


def closed(ring):
    return [list(p) for p in ring] + [list(ring[0])]


def square_ring(x, y, size):
    return [(x, y), (x + size, y), (x + size, y + size), (x, y + size)]


class Maps(unittest.TestCase):
    """Maps' polygons (GeoJSON, shapefiles) as planar domains: rings as closed
    loops, holes and islands by nesting; adjacent regions share edges, which
    the even-odd rule of --repair-loops, always on for maps, reads as their
    union."""

    def geojson(self, name, document):
        import json
        with open(path(name), "w") as f:
            json.dump(document, f)
        return path(name)

    def area_of(self, domain, *options):
        out = path(os.path.basename(domain) + ".vtp")
        r = run("polygon", "-q", "-n", "20", "-i", "10", *options, "-o", out, domain)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        return mass_sum(read_cells(os.path.basename(out)))

    def test_geojson_polygons_holes_and_islands(self):
        # A 4 x 4 square with a unit hole, and two unit islands: area 17; a
        # point and a feature without geometry are skipped.
        document = {"type": "FeatureCollection", "features": [
            {"type": "Feature", "properties": {"name": "land"},
             "geometry": {"type": "Polygon", "coordinates": [
                 closed(square_ring(0, 0, 4)), closed(square_ring(1, 1, 1))]}},
            {"type": "Feature", "properties": {}, "geometry": {
                "type": "MultiPolygon", "coordinates": [
                    [closed(square_ring(10, 0, 1))], [closed(square_ring(12, 0, 1))]]}},
            {"type": "Feature", "properties": {}, "geometry": {"type": "Point",
                                                               "coordinates": [5, 5]}},
            {"type": "Feature", "properties": {}, "geometry": None}]}
        self.assertAlmostEqual(self.area_of(self.geojson("land.geojson", document)), 17.0,
                               delta=1e-9)

    def test_adjacent_regions_make_their_union(self):
        # Two regions sharing an edge, as on every map: read by the even-odd
        # rule of --repair-loops without asking (with its warning); the
        # same loops from a .vtp are refused, naming the option.
        document = {"type": "GeometryCollection", "geometries": [
            {"type": "Polygon", "coordinates": [closed(square_ring(0, 0, 1))]},
            {"type": "Polygon", "coordinates": [closed(square_ring(1, 0, 1))]}]}
        regions = self.geojson("regions.geojson", document)
        r = run("polygon", "-q", "-n", "10", "-o", path("regions.vtp"), regions)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("even-odd", r.stderr + r.stdout)
        self.assertAlmostEqual(mass_sum(read_cells("regions.vtp")), 2.0, delta=1e-9)
        loops = vtkPolyData()
        points = vtkPoints()
        lines = vtkCellArray()
        for ring in (square_ring(0, 0, 1), square_ring(1, 0, 1)):
            lines.InsertNextCell(5)
            first = points.GetNumberOfPoints()
            for p in ring:
                lines.InsertCellPoint(points.InsertNextPoint(p[0], p[1], 0))
            lines.InsertCellPoint(first)
        loops.SetPoints(points)
        loops.SetLines(lines)
        r = run("polygon", "-q", "-n", "10", "-o", path("regions2.vtp"),
                write(vtkXMLPolyDataWriter, loops, "regions_loops.vtp"))
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn("--repair-loops", r.stderr)

    def test_shapefile_polygons(self):
        # Polygon records (one with a hole), a null shape; and PolygonZ.
        records = [[closed(square_ring(0, 0, 4)), closed(square_ring(1, 1, 1))], None,
                   [closed(square_ring(10, 0, 2))]]
        self.assertAlmostEqual(self.area_of(write_shapefile("land.shp", records)), 19.0,
                               delta=1e-9)
        self.assertAlmostEqual(
            self.area_of(write_shapefile("landz.shp", records, shape_type=15)), 19.0, delta=1e-9)

    def test_bad_maps(self):
        def fails(domain, *words):
            r = run("polygon", "-q", "-n", "5", "-o", path("bad_map.vtp"), domain)
            self.assertEqual(r.returncode, 2, domain + ": " + r.stdout + r.stderr)
            for w in words:
                self.assertIn(w, r.stderr)
            self.assertNotIn("Segmentation", r.stderr)

        with open(path("not.geojson"), "w") as f:
            f.write("{ this is not json")
        fails(path("not.geojson"), "not a JSON file")
        fails(self.geojson("notgeo.geojson", {"features": []}), "not valid GeoJSON",
              "no \"type\"")
        fails(self.geojson("open.geojson", {"type": "Polygon", "coordinates": [
            [[0, 0], [1, 0], [1, 1], [0, 1]]]}), "ring 0", "not closed")
        fails(self.geojson("points.geojson", {"type": "MultiPoint", "coordinates": [[0, 0]]}),
              "no Polygon")
        fails(write_shapefile("lines.shp", [[closed(square_ring(0, 0, 1))]], shape_type=3),
              "PolyLine", "bound no area")
        good = write_shapefile("cut.shp", [[closed(square_ring(0, 0, 1))]])
        with open(good, "rb") as f:
            data = f.read()
        with open(path("cut.shp"), "wb") as f:
            f.write(data[:-20])  # the header still claims the whole record
        fails(path("cut.shp"), "record 1")
        with open(path("notashape.shp"), "wb") as f:
            f.write(b"\0" * 120)
        fails(path("notashape.shp"), "not a shapefile")


class BadInput(unittest.TestCase):
    def assertFails(self, result, status, *words):
        self.assertEqual(result.returncode, status, result.stdout + result.stderr)
        for w in words:
            self.assertIn(w, result.stderr)
        self.assertNotIn("Segmentation", result.stderr)

    def test_missing_file(self):
        self.assertFails(run("polygon", path("no_such_domain.vtp")), 2, "cannot open",
                         "no_such_domain.vtp", "No such file")
        self.assertFails(run("volume", path("no_such_domain.stl")), 2, "cannot open")

    def test_unreadable_files(self):
        garbage = path("garbage.vtp")
        with open(garbage, "w") as f:
            f.write("this is not a VTK XML file\n")
        self.assertFails(run("polygon", garbage), 2, "cannot read", "garbage.vtp")
        bad_off = path("garbage.off")
        with open(bad_off, "w") as f:
            f.write("PLY\n3 1 0\n")
        self.assertFails(run("polygon", bad_off), 2, "line 1", "expected the header OFF")
        short_off = path("short.off")
        with open(short_off, "w") as f:
            f.write("OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n")
        self.assertFails(run("polygon", short_off), 2, "ends after 3 of 4 vertices")
        out_of_range = path("range.off")
        with open(out_of_range, "w") as f:
            f.write("OFF\n3 1 0\n0 0 0\n1 0 0\n1 1 0\n3 0 1 7\n")
        self.assertFails(run("polygon", out_of_range), 2, "vertex 7, out of range")
        cloud = path("cloud.ply")  # points only, as scanners write them
        with open(cloud, "w") as f:
            f.write("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                    "property float y\nproperty float z\nelement face 0\n"
                    "property list uchar int vertex_indices\nend_header\n"
                    "0 0 0\n1 0 0\n0 1 0\n")
        self.assertFails(run("surface", cloud), 2, "3 points and no cells", "point cloud")
        # PLY files that contradict their header: VTK's parser crashes on
        # these unless cvt checks them first.
        ply_header = ("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                      "property float y\nproperty float z\n")
        no_face_element = path("no_face_element.ply")  # like assimp's issue623.ply
        with open(no_face_element, "w") as f:
            f.write(ply_header + "property list uchar uint vertex_indices\nend_header\n"
                    "0 0 0\n1 0 0\n0 1 0\n")
        self.assertFails(run("surface", no_face_element), 2, "list property 'vertex_indices'",
                         "element face")
        short_line = path("short_line.ply")
        with open(short_line, "w") as f:
            f.write(ply_header + "element face 1\nproperty list uchar int vertex_indices\n"
                    "end_header\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n")
        self.assertFails(run("surface", short_line), 2, "line 11", "fewer values")
        short_list = path("short_list.ply")
        with open(short_list, "w") as f:
            f.write(ply_header + "element face 1\nproperty list uchar int vertex_indices\n"
                    "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n")
        self.assertFails(run("volume", short_list), 2, "line 13", "fewer values")
        truncated = path("truncated.ply")
        with open(truncated, "wb") as f:
            f.write((ply_header.replace("ascii", "binary_little_endian") +
                     "end_header\n").encode() + bytes(30))
        self.assertFails(run("surface", truncated), 2, "ends inside item 2", "element 'vertex'")
        empty_ply = path("empty.ply")
        open(empty_ply, "w").close()
        self.assertFails(run("polygon", empty_ply), 2, "the file is empty")
        # A closed surface given to 'polygon': a volume, not the planar CVT asked for.
        tetra = path("tetra.off")
        with open(tetra, "w") as f:
            f.write("OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                    "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n")
        self.assertFails(run("polygon", tetra), 2, "is not planar", "for 'cvt volume'")
        if os.path.exists(path("missing.xyz")):
            os.remove(path("missing.xyz"))
        self.assertFails(run("polygon", path("missing.xyz")), 2, "cannot open")  # before the kind
        unknown = path("domain.xyz")
        with open(unknown, "w") as f:
            f.write("1 2 3\n")
        self.assertFails(run("polygon", unknown), 2, "unknown file kind '.xyz'")
        self.assertFails(run("polygon", OUT), 2, "is a folder")

    def test_bad_options(self):
        domain = write(vtkXMLPolyDataWriter, octagon(), "octagon_bad.vtp")
        self.assertFails(run(), 2, "no command given", "cvt --help")
        self.assertFails(run("triangulate", domain), 2, "unknown command 'triangulate'")
        self.assertFails(run("-n", "5", "polygon", domain), 2, "command (polygon, volume or surface) comes first")
        self.assertFails(run("polygon", "--sites", "abc", domain), 2, "--sites wants a whole number")
        self.assertFails(run("polygon", "--sites", "0", domain), 2, "between 1 and")
        self.assertFails(run("polygon", "--method", "gradient-descent", domain), 2, "unknown method")
        self.assertFails(run("polygon", "--tolerance", "-1", domain), 2, "must not be negative")
        self.assertFails(run("polygon", "--switch-tolerance", "0", domain), 2, "must be positive")
        self.assertFails(run("polygon", "--tolerance-mode", "relative", domain), 2,
                         "unknown --tolerance-mode 'relative' (scaled or absolute)")
        self.assertFails(run("surface", "--tolerance-mode", "absolute", domain), 2,
                         "--tolerance-mode is for polygon and volume")
        self.assertFails(run("polygon", "--frobnicate", domain), 2, "unknown option --frobnicate")
        self.assertFails(run("polygon", domain, "-n"), 2, "-n needs a value")
        self.assertFails(run("polygon", "-o", path("cells.png"), domain), 2, "--output must end in .vtp")
        self.assertFails(run("volume", "-o", path("cells.vtp"), domain), 2, "--output must end in .vtu")
        self.assertFails(run("polygon"), 2, "no input file given")
        self.assertFails(run("polygon", domain, domain), 2, "one input file only")
        self.assertFails(run("polygon", "--density-array", "nothing", domain), 2,
                         "has no point array 'nothing'")

    def test_failing_computation_and_output(self):
        bow = path("bowtie.off")  # a self-intersecting loop with non-zero signed area
        with open(bow, "w") as f:
            f.write("OFF\n5 1 0\n0 0 0\n2 0 0\n0 1 0\n2 1 0\n1 -1 0\n5 0 4 1 2 3\n")
        r = run("polygon", "-q", bow)
        self.assertFails(r, 1, "the CVT failed")
        self.assertIn("--repair-loops reads such loops", r.stderr)  # the way out, in CLI words
        # Read as its even-odd region: the triangles (0,0) (1,-1) (2,0) (1,0.5)
        # and (1,0.5) (0,1) (2,1) on either side of the crossing at (1, 0.5).
        r = run("polygon", "-q", "-n", "20", "--repair-loops", "-o", path("bowtie_cells.vtp"), bow)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("even-odd region", r.stderr)  # the warning says what was changed
        self.assertAlmostEqual(mass_sum(read_cells("bowtie_cells.vtp")), 2.0, delta=1e-12)
        domain = write(vtkXMLPolyDataWriter, octagon(), "octagon_out.vtp")
        self.assertFails(run("polygon", "-q", "-n", "10", "-o", "/nonexistent/folder/cells.vtp", domain),
                         1, "cannot write '/nonexistent/folder/cells.vtp'")


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
