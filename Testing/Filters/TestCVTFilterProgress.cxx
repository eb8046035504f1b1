// The per-iteration progress of vtkCVTFilter and vtkCCVTRemesher: what a
// ProgressEvent observer sees through GetCurrentIteration/Energy/
// GradientNorm is, row by row, the convergence history the filter outputs,
// and the progress text says it.
#include "vtkCCVTRemesher.h"
#include "vtkCVTFilter.h"

#include "CVTFilterTestUtilities.h"

#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkNew.h"
#include "vtkTable.h"
#include "vtkVariant.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace
{
struct Seen
{
  int Iteration;
  double Energy;
  double GradientNorm;
  std::string Text;
};

/// A regular octahedron (vertices at distance 1 on the axes): a closed surface.
vtkSmartPointer<vtkPolyData> octahedron()
{
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  const double v[6][3] = { { 1, 0, 0 }, { -1, 0, 0 }, { 0, 1, 0 }, { 0, -1, 0 }, { 0, 0, 1 },
    { 0, 0, -1 } };
  for (const auto& p : v)
  {
    points->InsertNextPoint(p);
  }
  const vtkIdType faces[8][3] = { { 0, 2, 4 }, { 2, 1, 4 }, { 1, 3, 4 }, { 3, 0, 4 }, { 2, 0, 5 },
    { 1, 2, 5 }, { 3, 1, 5 }, { 0, 3, 5 } };
  vtkNew<vtkCellArray> polys;
  for (const auto& f : faces)
  {
    polys->InsertNextCell(3, f);
  }
  pd->SetPoints(points);
  pd->SetPolys(polys);
  return pd;
}

/// Runs the filter with an observer and checks what it saw against the
/// history output.
template <typename Filter>
void expectProgressMatchesHistory(Filter* filter)
{
  EXPECT_EQ(filter->GetCurrentIteration(), -1);

  std::vector<Seen> seen;
  vtkNew<vtkCallbackCommand> observer;
  observer->SetClientData(&seen);
  observer->SetCallback([](vtkObject* caller, unsigned long, void* clientData, void*) {
    auto* f = static_cast<Filter*>(caller);
    auto* all = static_cast<std::vector<Seen>*>(clientData);
    // The executive adds events of its own (before the first iteration,
    // after the last): count each iteration once.
    if (f->GetCurrentIteration() >= 0 && (all->empty() || all->back().Iteration != f->GetCurrentIteration()))
    {
      all->push_back({ f->GetCurrentIteration(),
        f->GetCurrentEnergy(), f->GetCurrentGradientNorm(),
        f->GetProgressText() ? f->GetProgressText() : "" });
    }
  });
  filter->AddObserver(vtkCommand::ProgressEvent, observer);
  filter->Update();

  vtkTable* history = filter->GetHistoryOutput();
  ASSERT_GT(history->GetNumberOfRows(), 2);
  ASSERT_EQ(seen.size(), static_cast<std::size_t>(history->GetNumberOfRows()));
  for (vtkIdType r = 0; r < history->GetNumberOfRows(); ++r)
  {
    const Seen& s = seen[static_cast<std::size_t>(r)];
    EXPECT_EQ(s.Iteration, history->GetValueByName(r, "Iteration").ToInt());
    EXPECT_EQ(s.Energy, history->GetValueByName(r, "Energy").ToDouble());
    EXPECT_EQ(s.GradientNorm, history->GetValueByName(r, "GradientNorm").ToDouble());
    EXPECT_NE(s.Text.find("iteration " + std::to_string(s.Iteration)), std::string::npos) << s.Text;
  }
  // After the update the accessors hold the last iteration.
  EXPECT_EQ(filter->GetCurrentIteration(), seen.back().Iteration);
}
} // namespace

TEST(CVTFilterProgress, ObserversSeeEveryIterationOfTheHistory)
{
  vtkNew<vtkCVTFilter> filter;
  filter->SetInputData(cvttest::polygons({ cvttest::square(0.0, 0.0, 1.0) }));
  filter->SetNumberOfSites(30);
  filter->SetRandomSeed(5);
  filter->SetMaximumNumberOfIterations(40);
  expectProgressMatchesHistory(filter.Get());
}

TEST(CVTFilterProgress, RemesherObserversSeeEveryIterationOfTheHistory)
{
  vtkNew<vtkCCVTRemesher> remesher;
  remesher->SetInputData(octahedron());
  remesher->SetNumberOfSites(40);
  remesher->SetRandomSeed(2);
  remesher->SetMaximumNumberOfIterations(30);
  expectProgressMatchesHistory(remesher.Get());
}
