// vtkCVTFilter's per-iteration progress: what a ProgressEvent observer sees
// through GetCurrentIteration/Energy/GradientNorm is, row by row, the
// convergence history the filter outputs, and the progress text says it.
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
}

TEST(CVTFilterProgress, ObserversSeeEveryIterationOfTheHistory)
{
  vtkNew<vtkCVTFilter> filter;
  filter->SetInputData(cvttest::polygons({ cvttest::square(0.0, 0.0, 1.0) }));
  filter->SetNumberOfSites(30);
  filter->SetRandomSeed(5);
  filter->SetMaximumNumberOfIterations(40);
  EXPECT_EQ(filter->GetCurrentIteration(), -1);

  std::vector<Seen> seen;
  vtkNew<vtkCallbackCommand> observer;
  observer->SetClientData(&seen);
  observer->SetCallback([](vtkObject* caller, unsigned long, void* clientData, void*) {
    auto* f = static_cast<vtkCVTFilter*>(caller);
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
