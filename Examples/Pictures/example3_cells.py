"""Picture of the paper's Example 3 like its Fig. 8: the cells colored by
mass, the non-hexagonal cells (more or fewer than six edges) marked in blue,
for the initial random sites, Lloyd's method after 1000 iterations, L-BFGS(7)
and P-L-BFGS(20,20) at |grad F| <= 1e-7, all from the same 2000 random
sites.

    PYTHONPATH=build/lib/python3/dist-packages xvfb-run -a /usr/bin/python3 example3_cells.py OUT.png

Debian's VTK renders through GLX even offscreen: hence xvfb-run without a
display. Prints the number of non-hexagonal cells of each panel.
"""
import math
import sys

import vtkcvt
from vtkmodules.vtkCommonCore import vtkIntArray, vtkLookupTable, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkDataObject, vtkPolyData
from vtkmodules.vtkFiltersCore import vtkThreshold
from vtkmodules.vtkIOImage import vtkPNGWriter
from vtkmodules.vtkRenderingAnnotation import vtkScalarBarActor
from vtkmodules.vtkRenderingCore import (vtkActor, vtkDataSetMapper, vtkPolyDataMapper,
                                         vtkRenderer, vtkRenderWindow, vtkTextActor,
                                         vtkWindowToImageFilter)
import vtkmodules.vtkRenderingFreeType  # noqa: F401 (text)
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401 (the render window)

SITES, SEED = 2000, 0
PANEL = 700
BAR = 190  # width of the mass scale on the right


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


def tessellate(method, iterations, memory=7):
    cvt = vtkcvt.vtkCVTFilter()
    cvt.SetInputData(octagon())
    cvt.SetNumberOfSites(SITES)
    cvt.SetRandomSeed(SEED)
    cvt.SetMethod(method)
    cvt.SetMaximumNumberOfIterations(iterations)
    cvt.SetLBFGSMemory(memory)
    cvt.SetHessianUpdatePeriod(20)
    cvt.SetComputeStability(False)
    cvt.SetGradientTolerance(1e-7)
    cvt.SetToleranceModeToAbsolute()  # the paper's |grad F| <= 1e-7 on its octagon
    cvt.Update()
    cells = cvt.GetOutput(0)
    if cells.GetNumberOfCells() == 0:
        sys.exit("example3_cells: the CVT failed")
    return cells


def side_count(cells, cell_id, tolerance=1e-6):
    """Edges of a cell polygon, not counting collinear vertices (a straight
    run of the boundary split by a clipping vertex is one edge)."""
    ids = cells.GetCell(cell_id).GetPointIds()
    p = [cells.GetPoint(ids.GetId(i))[:2] for i in range(ids.GetNumberOfIds())]
    corners = 0
    for i in range(len(p)):
        a, b, c = p[i - 1], p[i], p[(i + 1) % len(p)]
        u = (b[0] - a[0], b[1] - a[1])
        v = (c[0] - b[0], c[1] - b[1])
        lu, lv = math.hypot(*u), math.hypot(*v)
        if lu < 1e-12 or lv < 1e-12:
            continue  # a repeated vertex
        if abs(u[0] * v[1] - u[1] * v[0]) / (lu * lv) > tolerance:
            corners += 1
    return corners


def mark_hexagons(cells):
    marks = vtkIntArray()
    marks.SetName("Hexagonal")
    non_hexagonal = 0
    for c in range(cells.GetNumberOfCells()):
        hexagon = side_count(cells, c) == 6
        marks.InsertNextValue(1 if hexagon else 0)
        non_hexagonal += 0 if hexagon else 1
    cells.GetCellData().AddArray(marks)
    return non_hexagonal


def mass_colors(mass_range):
    lut = vtkLookupTable()
    lut.SetHueRange(0.13, 0.0)        # pale yellow (small mass) to red (large)
    lut.SetSaturationRange(0.25, 1.0)
    lut.SetValueRange(1.0, 0.8)
    lut.SetTableRange(mass_range)
    lut.Build()
    return lut


def panel(cells, title, lut, viewport):
    mass_range = lut.GetTableRange()
    mapper = vtkPolyDataMapper()
    mapper.SetInputData(cells)
    mapper.SetScalarModeToUseCellFieldData()
    mapper.SelectColorArray("Mass")
    mapper.SetLookupTable(lut)
    mapper.SetScalarRange(mass_range)
    mapper.ScalarVisibilityOn()
    actor = vtkActor()
    actor.SetMapper(mapper)
    actor.GetProperty().EdgeVisibilityOn()
    actor.GetProperty().SetEdgeColor(0.3, 0.3, 0.3)

    odd = vtkThreshold()                  # the non-hexagonal cells
    odd.SetInputData(cells)
    odd.SetInputArrayToProcess(0, 0, 0, vtkDataObject.FIELD_ASSOCIATION_CELLS, "Hexagonal")
    odd.SetLowerThreshold(-0.5)
    odd.SetUpperThreshold(0.5)
    odd_mapper = vtkDataSetMapper()
    odd_mapper.SetInputConnection(odd.GetOutputPort())
    odd_mapper.ScalarVisibilityOff()
    odd_actor = vtkActor()
    odd_actor.SetMapper(odd_mapper)
    odd_actor.GetProperty().SetColor(0.15, 0.35, 0.95)
    odd_actor.GetProperty().SetOpacity(0.75)
    odd_actor.GetProperty().EdgeVisibilityOn()
    odd_actor.GetProperty().SetEdgeColor(0.0, 0.1, 0.6)
    odd_actor.SetPosition(0, 0, 1e-3)

    text = vtkTextActor()
    text.SetInput(title)
    text.GetTextProperty().SetFontSize(20)
    text.GetTextProperty().SetColor(0, 0, 0)
    text.SetPosition(14, PANEL - 58)

    renderer = vtkRenderer()
    renderer.SetViewport(*viewport)
    renderer.SetBackground(1, 1, 1)
    renderer.AddActor(actor)
    renderer.AddActor(odd_actor)
    renderer.AddViewProp(text)
    camera = renderer.GetActiveCamera()
    camera.ParallelProjectionOn()
    camera.SetFocalPoint(0, 0.22, 0)  # room for the title above the octagon
    camera.SetPosition(0, 0.22, 10)
    camera.SetViewUp(0, 1, 0)
    camera.SetParallelScale(2.3)
    renderer.ResetCameraClippingRange()
    return renderer


def main():
    output = sys.argv[1] if len(sys.argv) > 1 else "example3_cells.png"
    runs = [("initial sites (2000, random)", vtkcvt.vtkCVTFilter.LLOYD, 0, 7),
            ("Lloyd, 1000 iterations", vtkcvt.vtkCVTFilter.LLOYD, 1000, 7),
            ("L-BFGS(7), |grad F| <= 1e-7", vtkcvt.vtkCVTFilter.LBFGS, 1000, 7),
            ("P-L-BFGS(20,20), |grad F| <= 1e-7", vtkcvt.vtkCVTFilter.PLBFGS, 1000, 20)]
    results = []
    for title, method, iterations, memory in runs:
        cells = tessellate(method, iterations, memory)
        odd = mark_hexagons(cells)
        done = int(cells.GetFieldData().GetArray("Iterations").GetValue(0))
        results.append((cells, "%s\n%d iterations, %d non-hexagonal cells" % (title, done, odd)))
        print("%-34s %5d iterations  F = %.8e  non-hexagonal cells: %d" % (
            title, done, cells.GetFieldData().GetArray("Energy").GetValue(0), odd))
    # One mass scale for all panels: the converged cells' range.
    mass_range = results[-1][0].GetCellData().GetArray("Mass").GetRange()
    lut = mass_colors(mass_range)
    width = PANEL * len(results) + BAR
    window = vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(width, PANEL)
    for k, (cells, title) in enumerate(results):
        window.AddRenderer(panel(cells, title, lut,
                                 (k * PANEL / width, 0, (k + 1) * PANEL / width, 1)))
    bar = vtkScalarBarActor()
    bar.SetLookupTable(lut)
    bar.SetTitle("Mass")
    bar.SetNumberOfLabels(5)
    bar.SetLabelFormat("%.2e")
    bar.SetPosition(0.05, 0.1)
    bar.SetWidth(0.8)
    bar.SetHeight(0.8)
    bar.GetTitleTextProperty().SetColor(0, 0, 0)
    bar.GetLabelTextProperty().SetColor(0, 0, 0)
    legend = vtkTextActor()
    legend.SetInput("blue: not\nhexagonal")
    legend.GetTextProperty().SetColor(0.0, 0.1, 0.6)
    legend.GetTextProperty().SetFontSize(18)
    legend.SetPosition(10, 20)
    side = vtkRenderer()
    side.SetViewport(len(results) * PANEL / width, 0, 1, 1)
    side.SetBackground(1, 1, 1)
    side.AddViewProp(bar)
    side.AddViewProp(legend)
    window.AddRenderer(side)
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
