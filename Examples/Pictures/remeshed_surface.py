"""Picture of a surface remeshed by constrained CVT (vtkCCVTRemesher): the
input triangle mesh and the remesh side by side, edges drawn.

    PYTHONPATH=build/lib/python3/dist-packages xvfb-run -a /usr/bin/python3 \\
        remeshed_surface.py SURFACE.off SITES OUT.png [REMESH.vtp]

The input is read from an .off file (triangles or polygons); the remesh has
SITES vertices (L-BFGS, the remesher's defaults otherwise) and is also
written to REMESH.vtp when given. Prints the remesher's mesh report.
"""
import sys

import vtkcvt
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
from vtkmodules.vtkFiltersCore import vtkPolyDataNormals
from vtkmodules.vtkIOImage import vtkPNGWriter
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter
from vtkmodules.vtkRenderingCore import (vtkActor, vtkPolyDataMapper, vtkRenderer,
                                         vtkRenderWindow, vtkTextActor, vtkWindowToImageFilter)
import vtkmodules.vtkRenderingFreeType  # noqa: F401 (text)
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401 (the render window)

PANEL = 800


def read_off(path):
    with open(path) as f:
        words = [w for line in f for w in line.split("#")[0].split()]
    if words[0] != "OFF":
        sys.exit("remeshed_surface: %s is not an OFF file" % path)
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
    mesh = vtkPolyData()
    mesh.SetPoints(points)
    mesh.SetPolys(polys)
    return mesh


def panel(mesh, title, viewport, camera):
    normals = vtkPolyDataNormals()  # smooth shading under the drawn edges
    normals.SetInputData(mesh)
    normals.SplittingOff()
    mapper = vtkPolyDataMapper()
    mapper.SetInputConnection(normals.GetOutputPort())
    mapper.ScalarVisibilityOff()
    actor = vtkActor()
    actor.SetMapper(mapper)
    actor.GetProperty().SetColor(0.93, 0.82, 0.62)
    actor.GetProperty().EdgeVisibilityOn()
    actor.GetProperty().SetEdgeColor(0.2, 0.2, 0.25)
    actor.GetProperty().SetLineWidth(1.0)
    text = vtkTextActor()
    text.SetInput(title)
    text.GetTextProperty().SetFontSize(20)
    text.GetTextProperty().SetColor(0, 0, 0)
    text.SetPosition(14, PANEL - 60)
    renderer = vtkRenderer()
    renderer.SetViewport(*viewport)
    renderer.SetBackground(1, 1, 1)
    renderer.AddActor(actor)
    renderer.AddViewProp(text)
    renderer.SetActiveCamera(camera)
    return renderer


def main():
    surface, sites, output = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    mesh = read_off(surface)
    remesher = vtkcvt.vtkCCVTRemesher()
    remesher.SetInputData(mesh)
    remesher.SetNumberOfSites(sites)
    remesher.SetRandomSeed(1)
    remesher.Update()
    remesh = remesher.GetOutput(0)
    if remesh.GetNumberOfPolys() == 0:
        sys.exit("remeshed_surface: the remeshing failed")
    fd = remesh.GetFieldData()
    print("remesh: %d vertices, %s after %d iterations; %s" % (
        remesh.GetNumberOfPoints(), fd.GetAbstractArray("StopReason").GetValue(0),
        fd.GetArray("Iterations").GetValue(0), fd.GetAbstractArray("MeshReport").GetValue(0)))
    if len(sys.argv) > 4:
        writer = vtkXMLPolyDataWriter()
        writer.SetInputData(remesh)
        writer.SetFileName(sys.argv[4])
        writer.Write()

    window = vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(2 * PANEL, PANEL)
    left = panel(mesh, "input: %d vertices, %d triangles" % (
        mesh.GetNumberOfPoints(), mesh.GetNumberOfCells()), (0, 0, 0.5, 1), None)
    camera = left.GetActiveCamera()
    right = panel(remesh, "constrained CVT remesh (L-BFGS): %d vertices, %d triangles" % (
        remesh.GetNumberOfPoints(), remesh.GetNumberOfPolys()), (0.5, 0, 1, 1), camera)
    window.AddRenderer(left)
    window.AddRenderer(right)
    left.ResetCamera()
    camera.Azimuth(20)
    camera.Elevation(10)
    camera.Zoom(1.3)
    left.ResetCameraClippingRange()
    window.Render()
    grab = vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.ReadFrontBufferOff()
    png = vtkPNGWriter()
    png.SetFileName(output)
    png.SetInputConnection(grab.GetOutputPort())
    png.Write()
    print("wrote", output)


main()
