// The demo: the CVT of the paper's Example 3 through the VTK pipeline.
//
// Regular octagon with vertices at radius 2 (at angles k * 45 degrees, so
// the bounding box is [-2, 2]^2), rho = 1, 2000 random sites, L-BFGS(7) to
// |grad F| <= 1e-7 (at most 1000 iterations). Writes into the output folder
//   cells.vtp    the restricted Voronoi cells (SiteId, Mass, Centroid, Energy)
//   sites.vtp    the sites (Mass, Gradient)
//   history.csv  Iteration, Energy, GradientNorm, Evaluations, Seconds
//   cells.png    the cells colored by Mass, rendered offscreen
// and prints a summary (the paper: 304 iterations, F = 1.0369816e-2).
//
//   cvt_demo [output-folder]      (default: out)
#include "vtkCVTFilter.h"

#include "Common/TableCSV.h"

#include "vtkActor.h"
#include "vtkCamera.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkExecutive.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkLookupTable.h"
#include "vtkNew.h"
#include "vtkPNGWriter.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkScalarBarActor.h"
#include "vtkStringArray.h"
#include "vtkTable.h"
#include "vtkTextProperty.h"
#include "vtkVariant.h"
#include "vtkWindowToImageFilter.h"
#include "vtkXMLPolyDataWriter.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <string>
#include <sys/stat.h>

using cvt::examples::writeCSV;

namespace
{

vtkNew<vtkPolyData> makeOctagon(double radius)
{
  vtkNew<vtkPolyData> octagon;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> polys;
  polys->InsertNextCell(8);
  const double pi = std::acos(-1.0);
  for (int k = 0; k < 8; ++k)
  {
    const double a = k * pi / 4.0;
    polys->InsertCellPoint(points->InsertNextPoint(radius * std::cos(a), radius * std::sin(a), 0.0));
  }
  octagon->SetPoints(points);
  octagon->SetPolys(polys);
  return octagon;
}

bool writePolyData(vtkPolyData* data, const std::string& path)
{
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputData(data);
  writer->SetFileName(path.c_str());
  writer->SetDataModeToAppended();
  return writer->Write() == 1;
}

bool renderPNG(vtkPolyData* cells, vtkPolyData* sites, const std::string& path)
{
  vtkDataArray* mass = cells->GetCellData()->GetArray("Mass");
  double range[2];
  mass->GetRange(range);

  vtkNew<vtkLookupTable> lut;
  lut->SetHueRange(0.667, 0.0); // blue (small) to red (large)
  lut->SetTableRange(range);
  lut->Build();

  vtkNew<vtkPolyDataMapper> cellMapper;
  cellMapper->SetInputData(cells);
  cellMapper->SetScalarModeToUseCellFieldData();
  cellMapper->SelectColorArray("Mass");
  cellMapper->SetLookupTable(lut);
  cellMapper->SetScalarRange(range);
  cellMapper->ScalarVisibilityOn();
  vtkNew<vtkActor> cellActor;
  cellActor->SetMapper(cellMapper);
  cellActor->GetProperty()->EdgeVisibilityOn();
  cellActor->GetProperty()->SetEdgeColor(0.15, 0.15, 0.15);
  cellActor->GetProperty()->SetLineWidth(1.0);

  vtkNew<vtkPolyDataMapper> siteMapper;
  siteMapper->SetInputData(sites);
  siteMapper->ScalarVisibilityOff();
  vtkNew<vtkActor> siteActor;
  siteActor->SetMapper(siteMapper);
  siteActor->GetProperty()->SetColor(0.0, 0.0, 0.0);
  siteActor->GetProperty()->SetPointSize(2.0);
  siteActor->SetPosition(0.0, 0.0, 1e-3); // in front of the cells

  vtkNew<vtkScalarBarActor> bar;
  bar->SetLookupTable(lut);
  bar->SetTitle("Mass");
  bar->SetNumberOfLabels(5);
  bar->SetLabelFormat("%.2e");
  bar->SetPosition(0.86, 0.1);
  bar->SetWidth(0.12);
  bar->SetHeight(0.8);
  bar->GetTitleTextProperty()->SetColor(0, 0, 0);
  bar->GetLabelTextProperty()->SetColor(0, 0, 0);

  vtkNew<vtkRenderer> renderer;
  renderer->AddActor(cellActor);
  renderer->AddActor(siteActor);
  renderer->AddViewProp(bar);
  renderer->SetBackground(1.0, 1.0, 1.0);
  renderer->SetViewport(0.0, 0.0, 1.0, 1.0);

  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetSize(1400, 1200);
  window->AddRenderer(renderer);
  renderer->ResetCamera();
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->ParallelProjectionOn();
  camera->SetParallelScale(2.1);
  camera->SetFocalPoint(0.35, 0.0, 0.0); // leave room for the scalar bar
  camera->SetPosition(0.35, 0.0, 10.0);
  camera->SetViewUp(0.0, 1.0, 0.0);
  renderer->ResetCameraClippingRange();
  window->Render();

  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->ReadFrontBufferOff();
  grab->Update();
  vtkNew<vtkPNGWriter> png;
  png->SetFileName(path.c_str());
  png->SetInputConnection(grab->GetOutputPort());
  png->Write();
  return png->GetErrorCode() == 0;
}

} // namespace

int main(int argc, char* argv[])
{
  const std::string folder = argc > 1 ? argv[1] : "out";
  ::mkdir(folder.c_str(), 0755); // may exist already

  vtkNew<vtkPolyData> octagon = makeOctagon(2.0);

  vtkNew<vtkCVTFilter> cvt;
  cvt->SetInputData(octagon);
  cvt->SetNumberOfSites(2000);
  cvt->SetRandomSeed(0);
  cvt->SetMethodToLBFGS();
  cvt->SetLBFGSMemory(7);
  cvt->SetGradientTolerance(1e-7);
  // The paper's criterion |grad F| <= 1e-7 as it stated it, in the units of
  // its octagon of radius 2 (the default scaled rule would read 1e-7 for
  // [-1,1]^2 and stop at 4.76e-7 here).
  cvt->SetToleranceModeToAbsolute();
  cvt->SetMaximumNumberOfIterations(1000);
  if (!cvt->GetExecutive()->Update())
  {
    std::cerr << "cvt_demo: the CVT failed (see the error above)\n";
    return 1;
  }

  vtkPolyData* cells = vtkPolyData::SafeDownCast(cvt->GetOutputDataObject(0));
  vtkPolyData* sites = cvt->GetSitesOutput();
  vtkTable* history = cvt->GetHistoryOutput();

  bool ok = writePolyData(cells, folder + "/cells.vtp");
  ok = writePolyData(sites, folder + "/sites.vtp") && ok;
  ok = writeCSV(history, folder + "/history.csv") && ok;
  ok = renderPNG(cells, sites, folder + "/cells.png") && ok;

  vtkFieldData* fd = cells->GetFieldData();
  const double energy = fd->GetArray("Energy")->GetTuple1(0);
  const double area = 8.0 * std::sqrt(2.0); // 2 sqrt(2) r^2
  const double n = 2000.0;
  const vtkIdType last = history->GetNumberOfRows() - 1;
  std::cout << std::setprecision(8)
            << "Example 3 (octagon, rho = 1, 2000 sites), "
            << vtkStringArray::SafeDownCast(fd->GetAbstractArray("Optimizer"))->GetValue(0)
            << "\n  iterations        " << fd->GetArray("Iterations")->GetTuple1(0)
            << "\n  evaluations       " << fd->GetArray("Evaluations")->GetTuple1(0)
            << "\n  seconds           " << history->GetValueByName(last, "Seconds").ToDouble()
            << "\n  F                 " << energy << "   (paper, L-BFGS(7): 1.0369816e-2)"
            << "\n  |grad F|          " << fd->GetArray("GradientNorm")->GetTuple1(0)
            << "\n  G_eff = F n/(2A^2) " << energy * n / (2.0 * area * area)
            << "   (hexagons: 5/(36 sqrt 3) = 0.0801875)"
            << "\n  stop              "
            << vtkStringArray::SafeDownCast(fd->GetAbstractArray("StopReason"))->GetValue(0)
            << "\n  wrote             " << folder << "/{cells.vtp, sites.vtp, history.csv, cells.png}"
            << std::endl;
  if (!ok)
  {
    std::cerr << "cvt_demo: writing the results into " << folder << " failed\n";
    return 1;
  }
  return 0;
}
