// cvt: centroidal Voronoi tessellations from the command line, on vtkCVT's
// VTK filters. `cvt --help` says how to use it; CommandLine.cxx holds the
// options, DomainReader.cxx the input formats, ProgressBar.cxx the progress.
//
// Exit status: 0 done, 1 the computation or writing failed, 2 a bad command
// line or input file.
#include "CommandLine.h"
#include "Common/TableCSV.h"
#include "DomainReader.h"
#include "ProgressBar.h"
#include "VTKMessages.h"

#include "vtkCCVTRemesher.h"
#include "vtkCVTFilter.h"
#include "vtkCVTPointSpread.h"

#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPolyData.h"
#include "vtkStringArray.h"
#include "vtkTable.h"
#include "vtkVariant.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

using cvt::examples::writeCSV;

namespace
{

enum ExitStatus
{
  Done = 0,
  Failed = 1,
  BadInput = 2
};


std::string fieldString(vtkFieldData* fd, const char* name)
{
  auto* array = vtkStringArray::SafeDownCast(fd->GetAbstractArray(name));
  return array && array->GetNumberOfValues() > 0 ? array->GetValue(0) : std::string("?");
}

std::string formatTolerance(double value)
{
  std::ostringstream text;
  text << value;
  return text.str();
}

double fieldNumber(vtkFieldData* fd, const char* name)
{
  vtkDataArray* array = fd->GetArray(name);
  return array && array->GetNumberOfTuples() > 0 ? array->GetTuple1(0) : 0.0;
}

/// A further output to write besides the main one (output 0).
struct ExtraOutput
{
  vtkDataObject* Data;
  std::string Path; ///< empty: not asked for
  const char* What;
};

/// The absolute bound on |grad F| the running filter stops at: vtkCVTFilter
/// sets it from GradientTolerance and the domain when it starts
/// (ToleranceMode); the remesher's GradientTolerance is absolute.
double runningTolerance(vtkCVTFilter* filter)
{
  return filter->GetEffectiveGradientTolerance();
}
double runningTolerance(vtkCCVTRemesher* filter)
{
  return filter->GetGradientTolerance();
}

/// Runs a configured filter (vtkCVTFilter or vtkCCVTRemesher) with the
/// progress bar, writes output 0 (`what`), the extra outputs and the
/// history, and prints the summary.
template <typename Filter>
int runAndWrite(Filter* filter, const cvtcli::Options& options, const char* what,
  const std::vector<ExtraOutput>& extras, double relativeTolerance = 0.0)
{
  cvtcli::ProgressBar bar(filter->GetMaximumNumberOfIterations(), filter->GetGradientTolerance(),
    !options.Quiet, relativeTolerance);
  struct Watch
  {
    Filter* Algorithm;
    cvtcli::ProgressBar* Bar;
  } watch{ filter, &bar };
  vtkNew<vtkCallbackCommand> progress;
  progress->SetClientData(&watch);
  progress->SetCallback([](vtkObject*, unsigned long, void* clientData, void*) {
    auto* w = static_cast<Watch*>(clientData);
    if (w->Algorithm->GetCurrentIteration() < 0)
    {
      return; // the executive's progress before the first iteration
    }
    w->Bar->setGradientTolerance(runningTolerance(w->Algorithm));
    w->Bar->update(w->Algorithm->GetCurrentIteration(), w->Algorithm->GetCurrentEnergy(),
      w->Algorithm->GetCurrentGradientNorm());
  });
  filter->AddObserver(vtkCommand::ProgressEvent, progress);

  std::string message;
  const bool ok = cvtcli::updateCapturingErrors(filter, message);
  bar.finish();
  if (!ok)
  {
    // The filter's hint names its property; here the option is the way.
    const std::string property = "(RepairLoops reads";
    const std::size_t at = message.find(property);
    if (at != std::string::npos)
    {
      message.replace(at, property.size(), "(--repair-loops reads");
    }
    std::cerr << "cvt: the CVT failed: " << message << "\n";
    return Failed;
  }

  vtkDataObject* result = filter->GetOutputDataObject(0);
  vtkFieldData* fd = result->GetFieldData();
  vtkTable* history = filter->GetHistoryOutput();
  const vtkIdType last = history->GetNumberOfRows() - 1;
  std::cout << std::setprecision(8) << "cvt " << cvtcli::commandName(options.Kind) << ": "
            << options.Input << ", " << fieldString(fd, "Optimizer") << "\n"
            << "  stop          " << fieldString(fd, "StopReason") << "\n"
            << "  iterations    " << fieldNumber(fd, "Iterations") << "\n"
            << "  evaluations   " << fieldNumber(fd, "Evaluations") << "\n"
            << "  seconds       "
            << (last >= 0 ? history->GetValueByName(last, "Seconds").ToDouble() : 0.0) << "\n"
            << "  F             " << fieldNumber(fd, "Energy") << "\n"
            << "  |grad F|      " << fieldNumber(fd, "GradientNorm") << "\n";
  // The optimizers stop on the stationarity measure, recorded in the
  // history: |grad F| without the outward parts of sites held on the
  // boundary of a non-convex domain (Objective::stationarity). Where such
  // sites remain, |grad F| itself stays above the tolerance.
  const double stationarity =
    last >= 0 ? history->GetValueByName(last, "GradientNorm").ToDouble() : 0.0;
  if (last >= 0 && !(std::abs(stationarity - fieldNumber(fd, "GradientNorm")) <=
        1e-6 * std::abs(stationarity)))
  {
    std::cout << "  stationarity  " << stationarity
              << " (|grad F| without the outward parts at the boundary: the stop tests it)\n";
  }
  if (fd->GetArray("EffectiveGradientTolerance"))
  {
    const std::string rule = options.ToleranceMode == "absolute"
      ? std::string("absolute")
      : "scaled: " + formatTolerance(options.Tolerance) + " x M L / (M0 L0)";
    std::cout << "  tolerance     " << fieldNumber(fd, "EffectiveGradientTolerance") << " ("
              << rule << ")\n";
  }
  if (options.StabilitySkipped)
  {
    std::cout << "  stable        not tested (" << options.Sites << " sites in a volume: the "
              << "test factors the Hessian, minutes beyond " << cvtcli::VolumeStabilityLimit
              << " sites; --stability runs it)\n";
  }
  if (fd->GetArray("IsStable"))
  {
    std::cout << "  stable        " << (fieldNumber(fd, "IsStable") != 0.0 ? "yes" : "no")
              << " (smallest Hessian eigenvalue " << fieldNumber(fd, "SmallestHessianEigenvalue")
              << ")\n";
  }
  if (fd->GetAbstractArray("MeshReport"))
  {
    std::cout << "  mesh          " << fieldString(fd, "MeshReport") << "\n";
  }
  if (fd->GetArray("FeatureLines"))
  {
    std::cout << "  features      " << fieldNumber(fd, "FeatureLines") << " feature lines, "
              << fieldNumber(fd, "FixedSites") << " fixed sites\n";
  }

  int status = Done;
  auto report = [&](bool written, const std::string& path, const std::string& kind) {
    if (written)
    {
      std::cout << "  wrote         " << path << " (" << kind << ")\n";
    }
    else
    {
      std::cerr << "cvt: cannot write '" << path << "': " << message << "\n";
      status = Failed;
    }
  };
  report(cvtcli::writeXML(result, options.Output, message), options.Output, what);
  for (const ExtraOutput& extra : extras)
  {
    if (!extra.Path.empty())
    {
      report(cvtcli::writeXML(extra.Data, extra.Path, message), extra.Path, extra.What);
    }
  }
  if (!options.HistoryOutput.empty())
  {
    message = "could not write the file";
    report(writeCSV(history, options.HistoryOutput), options.HistoryOutput, "history");
  }
  return status;
}

void configure(vtkCVTFilter* filter, const cvtcli::Options& options)
{
  filter->SetNumberOfSites(static_cast<vtkIdType>(options.Sites));
  filter->SetMethod(cvtcli::methodNumber(options.Method));
  filter->SetLBFGSMemory(options.Memory);
  filter->SetHessianUpdatePeriod(options.HessianPeriod);
  filter->SetLloydNewtonSwitchTolerance(options.SwitchTolerance);
  filter->SetComputeStability(options.Stability);
  filter->SetRepairLoops(options.RepairLoops);
  filter->SetGradientTolerance(options.Tolerance);
  if (options.ToleranceMode == "absolute")
  {
    filter->SetToleranceModeToAbsolute();
  }
  else
  {
    filter->SetToleranceModeToScaled();
  }
  filter->SetMaximumNumberOfIterations(options.MaxIterations);
  filter->SetRandomSeed(options.Seed);
  if (!options.DensityArray.empty())
  {
    filter->SetDensityArrayName(options.DensityArray.c_str());
  }
}

void checkDensityArray(vtkPointSet* domain, const cvtcli::Options& options)
{
  if (!options.DensityArray.empty() &&
    !domain->GetPointData()->GetArray(options.DensityArray.c_str()))
  {
    std::string names;
    for (int a = 0; a < domain->GetPointData()->GetNumberOfArrays(); ++a)
    {
      const char* name = domain->GetPointData()->GetArrayName(a);
      names += std::string(names.empty() ? "" : ", ") + (name ? name : "(unnamed)");
    }
    throw cvtcli::InputError("'" + options.Input + "' has no point array '" +
      options.DensityArray + "' (its point arrays: " + (names.empty() ? "none" : names) + ")");
  }
}

using vtkCVTPointSpread::relativeThickness;

// True when all points lie in one plane (the smallest principal extent is
// rounding): vtkCVTFilter would compute a planar CVT, not the volume asked for.
bool isPlanar(vtkPointSet* domain)
{
  return domain->GetNumberOfPoints() > 0 && !(relativeThickness(domain) > 1e-10);
}

// vtkCVTFilter on the domain with the options; writes the cells and sites.
int runCVTFilter(vtkPointSet* domain, const cvtcli::Options& options)
{
  checkDensityArray(domain, options);
  vtkNew<vtkCVTFilter> filter;
  filter->SetInputData(domain);
  configure(filter, options);
  return runAndWrite(filter.Get(), options, "cells",
    { { filter->GetSitesOutput(), options.SitesOutput, "sites" } });
}

int polygon(const cvtcli::Options& options)
{
  vtkSmartPointer<vtkPolyData> domain = cvtcli::readPolyData(options.Input);
  // Clearly three-dimensional: vtkCVTFilter would compute a volume CVT of a
  // closed surface, not the planar one asked for. (Slightly bent inputs go
  // on to the filter, whose plane fit names the farthest point.)
  if (relativeThickness(domain) > 1e-3)
  {
    throw cvtcli::InputError("'" + options.Input +
      "' is not planar (its points span three dimensions): 'cvt polygon' needs a planar "
      "domain; a closed surface is a volume, for 'cvt volume', and 'cvt surface' remeshes a "
      "surface");
  }
  return runCVTFilter(domain, options);
}

int volume(const cvtcli::Options& options)
{
  vtkSmartPointer<vtkPointSet> domain = cvtcli::readPointSet(options.Input);
  if (isPlanar(domain))
  {
    throw cvtcli::InputError("'" + options.Input +
      "' lies in one plane: that is a planar domain, for 'cvt polygon'; 'cvt volume' needs a "
      "closed surface or a tetrahedral mesh");
  }
  cvtcli::Options volumeOptions = options;
  if (options.Stability && !options.StabilityForced &&
    options.Sites > cvtcli::VolumeStabilityLimit)
  {
    volumeOptions.Stability = false;
    volumeOptions.StabilitySkipped = true;
  }
  return runCVTFilter(domain, volumeOptions);
}

int surface(const cvtcli::Options& options)
{
  vtkSmartPointer<vtkPolyData> domain = cvtcli::readPolyData(options.Input);
  checkDensityArray(domain, options);
  vtkNew<vtkCCVTRemesher> remesher;
  remesher->SetInputData(domain);
  remesher->SetNumberOfSites(static_cast<vtkIdType>(options.Sites));
  remesher->SetMethod(cvtcli::methodNumber(options.Method)); // lloyd or lbfgs (checked)
  remesher->SetLBFGSMemory(options.Memory);
  remesher->SetRandomSeed(options.Seed);
  remesher->SetRelativeGradientTolerance(options.RelativeTolerance);
  remesher->SetCornerAngle(options.CornerAngle);
  remesher->SetFeatureAngle(options.FeatureAngle);
  if (options.ToleranceGiven) // else the remesher's defaults, made for remeshing
  {
    remesher->SetGradientTolerance(options.Tolerance);
  }
  if (options.MaxIterationsGiven)
  {
    remesher->SetMaximumNumberOfIterations(options.MaxIterations);
  }
  if (!options.DensityArray.empty())
  {
    remesher->SetDensityArrayName(options.DensityArray.c_str());
  }
  return runAndWrite(remesher.Get(), options, "remesh",
    { { remesher->GetCellsOutput(), options.VoronoiOutput, "restricted Voronoi cells" } },
    options.RelativeTolerance);
}

} // namespace

int main(int argc, char* argv[])
{
  cvtcli::captureVTKMessages();
  cvtcli::Options options;
  try
  {
    options = cvtcli::parseCommandLine(argc, argv);
  }
  catch (const cvtcli::UsageError& e)
  {
    std::cerr << "cvt: " << e.what() << "\nTry 'cvt --help'.\n";
    return BadInput;
  }
  if (options.Kind == cvtcli::Command::Help || options.HelpOnly)
  {
    std::cout << cvtcli::helpText(options.Kind);
    return Done;
  }
  try
  {
    switch (options.Kind)
    {
      case cvtcli::Command::Polygon:
        return polygon(options);
      case cvtcli::Command::Volume:
        return volume(options);
      case cvtcli::Command::Surface:
        return surface(options);
      case cvtcli::Command::Help:
        break;
    }
  }
  catch (const cvtcli::InputError& e)
  {
    std::cerr << "cvt: " << e.what() << "\n";
    return BadInput;
  }
  catch (const std::exception& e)
  {
    std::cerr << "cvt: unexpected error: " << e.what() << "\n";
    return Failed;
  }
  return Done;
}
