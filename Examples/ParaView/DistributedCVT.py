"""Distributed CVT with the ParaView plugin: every MPI rank tessellates its
own piece of a multi-piece planar domain, and remeshes its own piece of a
multi-piece surface.

    mpirun --allow-run-as-root --oversubscribe -np 2 \\
        pvbatch DistributedCVT.py PLUGIN OUTPUT_DIR [SITES_PER_PIECE]

(PYTHONPATH must lead to ParaView's Python package: see the README.) The
script runs on rank 0; the pipeline runs on every rank. It writes the domain
as a partitioned file (OUTPUT_DIR/domain.pvtp, one regular polygon per
piece, as many pieces as ranks), reads it back with ParaView's parallel
reader (rank r reads piece r), runs "CVT Tessellation" with SITES_PER_PIECE
sites (default 200) on each piece, tags the cells with the rank that made
them (Process Ids) and writes them with the parallel writer
(OUTPUT_DIR/cells.pvtp, one piece per rank). Then it checks each written
piece: made by one rank, its sites all there, its masses summing to its
polygon's area; a failed check raises (pvbatch then exits non-zero). The
same for surfaces: OUTPUT_DIR/surface.pvtp (one sphere per piece) through
"CVT Remesh" (SITES_PER_PIECE vertices per piece) into
OUTPUT_DIR/remesh.pvtp, each piece checked: one rank, SITES_PER_PIECE
vertices, masses summing to its sphere's area.

What is distributed: the pieces, which are independent CVT problems, one per
rank. What is not (yet): one CVT across pieces (sites do not see the sites of
other ranks, so cells do not conform across piece boundaries), load
balancing, and the Delaunay triangulation itself.
"""
import glob
import math
import os
import sys

import paraview.simple as pvs
from paraview import servermanager
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader, vtkXMLPolyDataWriter

plugin, output = sys.argv[1], sys.argv[2]
sites = int(sys.argv[3]) if len(sys.argv) > 3 else 200
os.makedirs(output, exist_ok=True)
pvs.LoadPlugin(plugin, remote=False, ns=globals())

ranks = servermanager.ActiveConnection.GetNumberOfDataPartitions()
pieces = ranks


def regular_polygon(sides, radius, centre):
    points = vtkPoints()
    points.SetDataTypeToDouble()
    polys = vtkCellArray()
    polys.InsertNextCell(sides)
    for k in range(sides):
        a = 2 * math.pi * k / sides
        polys.InsertCellPoint(points.InsertNextPoint(
            centre[0] + radius * math.cos(a), centre[1] + radius * math.sin(a), 0.0))
    pd = vtkPolyData()
    pd.SetPoints(points)
    pd.SetPolys(polys)
    return pd


def polygon_area(sides, radius):
    return 0.5 * sides * radius * radius * math.sin(2 * math.pi / sides)


# The partitioned domain: piece p is a regular (p + 5)-gon of radius 2.
shapes = [(p + 5, 2.0, (4.5 * p, 0.0)) for p in range(pieces)]
header = ['<VTKFile type="PPolyData" version="0.1" byte_order="LittleEndian">',
          '  <PPolyData GhostLevel="0">',
          '    <PPoints><PDataArray type="Float64" NumberOfComponents="3"/></PPoints>']
for p, (n, r, c) in enumerate(shapes):
    writer = vtkXMLPolyDataWriter()
    writer.SetInputData(regular_polygon(n, r, c))
    writer.SetFileName(os.path.join(output, "domain_%d.vtp" % p))
    writer.Write()
    header.append('    <Piece Source="domain_%d.vtp"/>' % p)
header += ['  </PPolyData>', '</VTKFile>']
with open(os.path.join(output, "domain.pvtp"), "w") as f:
    f.write("\n".join(header) + "\n")

# The pipeline, on every rank: read my piece, tessellate it, tag, write.
domain = pvs.OpenDataFile(os.path.join(output, "domain.pvtp"))
cvt = CVTTessellation(Input=domain, NumberOfSites=sites, MaximumNumberOfIterations=300,  # noqa: F821
                      GradientTolerance=1e-6)
# "Process Ids" (ParaView >= 5.11) or "Process Id Scalars" (older).
tag = getattr(pvs, "ProcessIds", None) or getattr(pvs, "ProcessIdScalars")
tagged = tag(Input=cvt)
for old in glob.glob(os.path.join(output, "cells*")):
    if os.path.isfile(old):
        os.remove(old)
pvs.SaveData(os.path.join(output, "cells.pvtp"), proxy=tagged)

# Check what each rank wrote.
written = sorted(glob.glob(os.path.join(output, "cells", "cells_*.vtp")) +
                 glob.glob(os.path.join(output, "cells_*.vtp")))
print("ranks %d, pieces %d, %d sites per piece; pieces written: %d" %
      (ranks, pieces, sites, len(written)))
ok = len(written) == min(ranks, pieces)
expected = {}
for n, r, c in shapes:
    expected[round(c[0], 6)] = polygon_area(n, r)
for path in written:
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    cells = reader.GetOutput()
    cd = cells.GetCellData()
    tags = cd.GetArray("ProcessId") or cells.GetPointData().GetArray("ProcessId")
    ranks_in_piece = {int(tags.GetValue(i)) for i in range(tags.GetNumberOfTuples())}
    site_ids = {int(cd.GetArray("SiteId").GetValue(i)) for i in range(cells.GetNumberOfCells())}
    mass = sum(cd.GetArray("Mass").GetValue(i) for i in range(cells.GetNumberOfCells()))
    bounds = cells.GetBounds()
    centre_x = 0.5 * (bounds[0] + bounds[1])
    area = min(expected.items(), key=lambda kv: abs(kv[0] - centre_x))[1]
    index = int(os.path.basename(path)[len("cells_"):-len(".vtp")])
    fine = (ranks_in_piece == {index} and len(site_ids) == sites and
            abs(mass - area) <= 1e-9 * area)
    ok = ok and fine
    print("  %-40s rank %s: %5d cells, %4d sites, sum of masses %.12f (area %.12f) %s" %
          (os.path.relpath(path, output), sorted(ranks_in_piece), cells.GetNumberOfCells(),
           len(site_ids), mass, area, "ok" if fine else "WRONG"))

# The same for surfaces: piece p is a sphere of radius 1 + p / 4.
from vtkmodules.vtkFiltersCore import vtkMassProperties  # noqa: E402
from vtkmodules.vtkFiltersSources import vtkSphereSource  # noqa: E402

header = ['<VTKFile type="PPolyData" version="0.1" byte_order="LittleEndian">',
          '  <PPolyData GhostLevel="0">',
          '    <PPoints><PDataArray type="Float64" NumberOfComponents="3"/></PPoints>']
sphere_area = {}
for p in range(pieces):
    sphere = vtkSphereSource()
    sphere.SetRadius(1.0 + p / 4.0)
    sphere.SetCenter(4.5 * p, 0.0, 0.0)
    sphere.SetThetaResolution(32)
    sphere.SetPhiResolution(24)
    sphere.SetOutputPointsPrecision(1)  # double
    sphere.Update()
    area = vtkMassProperties()
    area.SetInputData(sphere.GetOutput())
    area.Update()
    sphere_area[round(4.5 * p, 6)] = area.GetSurfaceArea()
    writer = vtkXMLPolyDataWriter()
    writer.SetInputData(sphere.GetOutput())
    writer.SetFileName(os.path.join(output, "surface_%d.vtp" % p))
    writer.Write()
    header.append('    <Piece Source="surface_%d.vtp"/>' % p)
header += ['  </PPolyData>', '</VTKFile>']
with open(os.path.join(output, "surface.pvtp"), "w") as f:
    f.write("\n".join(header) + "\n")

surface = pvs.OpenDataFile(os.path.join(output, "surface.pvtp"))
remesh = CVTRemesh(Input=surface, NumberOfSites=sites, MaximumNumberOfIterations=60)  # noqa: F821
for old in glob.glob(os.path.join(output, "remesh*")):
    if os.path.isfile(old):
        os.remove(old)
pvs.SaveData(os.path.join(output, "remesh.pvtp"), proxy=tag(Input=remesh))
written = sorted(glob.glob(os.path.join(output, "remesh", "remesh_*.vtp")) +
                 glob.glob(os.path.join(output, "remesh_*.vtp")))
print("surfaces: %d pieces written" % len(written))
ok = ok and len(written) == pieces
for path in written:
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    mesh = reader.GetOutput()
    tags = mesh.GetPointData().GetArray("ProcessId") or mesh.GetCellData().GetArray("ProcessId")
    ranks_in_piece = {int(tags.GetValue(i)) for i in range(tags.GetNumberOfTuples())}
    mass = sum(mesh.GetPointData().GetArray("Mass").GetValue(i) for i in range(mesh.GetNumberOfPoints()))
    bounds = mesh.GetBounds()
    area = min(sphere_area.items(), key=lambda kv: abs(kv[0] - 0.5 * (bounds[0] + bounds[1])))[1]
    index = int(os.path.basename(path)[len("remesh_"):-len(".vtp")])
    fine = (ranks_in_piece == {index} and mesh.GetNumberOfPoints() == sites and
            abs(mass - area) <= 1e-9 * area)
    ok = ok and fine
    print("  %-40s rank %s: %5d vertices, %5d triangles, sum of masses %.12f (area %.12f) %s" %
          (os.path.relpath(path, output), sorted(ranks_in_piece), mesh.GetNumberOfPoints(),
           mesh.GetNumberOfPolys(), mass, area, "ok" if fine else "WRONG"))

if not ok:
    # An exception ends pvbatch with a non-zero status (under mpirun too);
    # sys.exit would skip MPI's finalization.
    raise RuntimeError("the distributed CVT check failed (see above)")
