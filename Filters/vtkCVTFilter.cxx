#include "vtkCVTFilter.h"

#include "vtkCVTConversion.h"
#include "vtkCVTProblem.h"

#include "Common/Errors.h"
#include "Optimization/OptimizerFactory.h"
#include "Optimization/Stability.h"

#include "vtkDataObject.h"
#include "vtkDataSet.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkImplicitFunction.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointSet.h"
#include "vtkPolyData.h"
#include "vtkTable.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <new>

vtkStandardNewMacro(vtkCVTFilter);
vtkCxxSetObjectMacro(vtkCVTFilter, DensityFunction, vtkImplicitFunction);

namespace
{
enum OutputPort
{
  CellsPort = 0,
  SitesPort = 1,
  HistoryPort = 2
};

// Output 0 of the type `kind` needs, made (or replaced) when it has another.
vtkDataObject* cellsOutputFor(vtkInformationVector* outputVector, vtkCVTProblem::Kind kind)
{
  vtkInformation* info = outputVector->GetInformationObject(CellsPort);
  vtkDataObject* current = info->Get(vtkDataObject::DATA_OBJECT());
  if (current && current->IsA(vtkCVTProblem::cellsTypeName(kind)))
  {
    return current;
  }
  vtkDataObject* cells = kind == vtkCVTProblem::Kind::Volume
    ? static_cast<vtkDataObject*>(vtkUnstructuredGrid::New())
    : static_cast<vtkDataObject*>(vtkPolyData::New());
  info->Set(vtkDataObject::DATA_OBJECT(), cells);
  cells->FastDelete();
  return cells;
}

// The factors of SCALED_TOLERANCE (vtkCVTFilter::ToleranceMode): |grad F|
// scales like M L and 1/2 sum_i |x_i - c_i|^2 like L^2, with M = \int rho
// over the domain and L = |Omega|^(1/d). Both factors are relative to the
// paper's [-1,1]^d with rho = 1 (M_0 = 2^d, L_0 = 2), where they come out
// as exactly 1 (4 * 2 / (4 * 2) in floating point too).
struct ToleranceScale
{
  double Gradient = 1.0;      ///< (M L) / (M_0 L_0)
  double SquaredLength = 1.0; ///< (L / L_0)^2
};

ToleranceScale scaleOf(vtkCVTProblem& problem, cvt::Objective& objective, const Eigen::VectorXd& x)
{
  const int d = problem.dimension();
  const double measure = problem.measure();
  const cvt::Density& rho = problem.density();
  double mass = 0.0;
  if (rho.isConstant())
  {
    mass = rho.constantValue() * measure;
  }
  else
  {
    // The cells partition the domain, so their masses add up to \int rho
    // (DESIGN.md), at any sites: one evaluation instead of a second
    // integration code.
    Eigen::VectorXd gradient;
    objective.evaluate(x, gradient);
    mass = objective.masses().sum();
  }
  const double length = d == 2 ? std::sqrt(measure) : std::cbrt(measure);
  const double referenceLength = 2.0;
  const double referenceMass = d == 2 ? 4.0 : 8.0;
  ToleranceScale scale;
  scale.Gradient = (mass * length) / (referenceMass * referenceLength);
  scale.SquaredLength = (length / referenceLength) * (length / referenceLength);
  return scale;
}

// a * b, kept finite (VTK_DOUBLE_MAX times a factor > 1 would be inf, which
// the optimizers refuse).
double finiteProduct(double a, double b)
{
  return std::min(a * b, std::numeric_limits<double>::max());
}
}

//------------------------------------------------------------------------------
vtkCVTFilter::vtkCVTFilter()
  : Method(LBFGS)
  , NumberOfSites(100)
  , RandomSeed(0)
  , MaximumNumberOfIterations(1000)
  , GradientTolerance(1e-7)
  , ToleranceMode(SCALED_TOLERANCE)
  , LBFGSMemory(7)
  , HessianUpdatePeriod(20)
  , LloydNewtonSwitchTolerance(1e-6)
  , ComputeStability(1)
  , DensityFunction(nullptr)
  , DensitySubdivisions(0)
  , RepairLoops(0)
  , DensityArrayName(nullptr)
  , CurrentIteration(-1)
  , CurrentEnergy(0.0)
  , CurrentGradientNorm(0.0)
  , EffectiveGradientTolerance(0.0)
{
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(3);
}

//------------------------------------------------------------------------------
vtkCVTFilter::~vtkCVTFilter()
{
  this->SetDensityFunction(nullptr);
  this->SetDensityArrayName(nullptr);
}

//------------------------------------------------------------------------------
const char* vtkCVTFilter::GetMethodAsString()
{
  switch (this->Method)
  {
    case LLOYD:
      return "Lloyd";
    case LBFGS:
      return "LBFGS";
    case PLBFGS:
      return "PLBFGS";
    case NEWTON:
      return "Newton";
    case LLOYD_NEWTON:
      return "LloydNewton";
  }
  return "Unknown";
}

//------------------------------------------------------------------------------
const char* vtkCVTFilter::GetToleranceModeAsString()
{
  switch (this->ToleranceMode)
  {
    case ABSOLUTE_TOLERANCE:
      return "Absolute";
    case SCALED_TOLERANCE:
      return "Scaled";
  }
  return "Unknown";
}

//------------------------------------------------------------------------------
void vtkCVTFilter::SetInitialSitesConnection(vtkAlgorithmOutput* output)
{
  this->SetInputConnection(1, output);
}

//------------------------------------------------------------------------------
void vtkCVTFilter::SetInitialSitesData(vtkDataObject* sites)
{
  this->SetInputData(1, sites);
}

//------------------------------------------------------------------------------
vtkPolyData* vtkCVTFilter::GetSitesOutput()
{
  return vtkPolyData::SafeDownCast(this->GetOutputDataObject(SitesPort));
}

//------------------------------------------------------------------------------
vtkTable* vtkCVTFilter::GetHistoryOutput()
{
  return vtkTable::SafeDownCast(this->GetOutputDataObject(HistoryPort));
}

//------------------------------------------------------------------------------
vtkMTimeType vtkCVTFilter::GetMTime()
{
  vtkMTimeType mtime = this->Superclass::GetMTime();
  if (this->DensityFunction)
  {
    mtime = std::max(mtime, this->DensityFunction->GetMTime());
  }
  return mtime;
}

//------------------------------------------------------------------------------
int vtkCVTFilter::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 0)
  {
    // vtkPolyData, vtkUnstructuredGrid, or a grid (vtkCVTGridConversion).
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
    return 1;
  }
  if (port == 1)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPointSet");
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
    return 1;
  }
  return 0;
}

//------------------------------------------------------------------------------
int vtkCVTFilter::FillOutputPortInformation(int port, vtkInformation* info)
{
  switch (port)
  {
    case CellsPort:
      // The concrete type follows the input (RequestDataObject).
      info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkDataObject");
      return 1;
    case SitesPort:
      info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkPolyData");
      return 1;
    case HistoryPort:
      info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkTable");
      return 1;
  }
  return 0;
}

//------------------------------------------------------------------------------
int vtkCVTFilter::RequestDataObject(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // Output 0's type follows the domain (vtkCVTProblem::kindOf). A domain
  // from an upstream filter that has not run yet is empty here: then the
  // current type stays (a vtkPolyData at first), and RequestData replaces
  // the object if the data turn out to be a volume.
  auto ensure = [outputVector](int port, const char* type, auto makeObject) {
    vtkInformation* info = outputVector->GetInformationObject(port);
    vtkDataObject* current = info->Get(vtkDataObject::DATA_OBJECT());
    if (!current || !current->IsA(type))
    {
      auto object = makeObject();
      info->Set(vtkDataObject::DATA_OBJECT(), object);
      object->FastDelete();
    }
  };
  vtkDataObject* input = vtkDataObject::GetData(inputVector[0], 0);
  if (input && !vtkDataSet::SafeDownCast(input))
  {
    vtkErrorMacro("the domain must be a vtkPolyData (planar polygons or a closed surface), a "
                  "vtkUnstructuredGrid (tetrahedra) or a grid (an image), got a "
      << input->GetClassName());
    return 0;
  }
  auto* polyData = vtkPolyData::SafeDownCast(input);
  vtkDataObject* current = outputVector->GetInformationObject(CellsPort)->Get(vtkDataObject::DATA_OBJECT());
  const bool unknown = polyData && polyData->GetNumberOfPoints() == 0;
  if (!(unknown && current && (current->IsA("vtkPolyData") || current->IsA("vtkUnstructuredGrid"))))
  {
    if (vtkCVTProblem::kindOf(input) == vtkCVTProblem::Kind::Volume)
    {
      ensure(CellsPort, "vtkUnstructuredGrid", [] { return vtkUnstructuredGrid::New(); });
    }
    else
    {
      ensure(CellsPort, "vtkPolyData", [] { return vtkPolyData::New(); });
    }
  }
  ensure(SitesPort, "vtkPolyData", [] { return vtkPolyData::New(); });
  ensure(HistoryPort, "vtkTable", [] { return vtkTable::New(); });
  return 1;
}

//------------------------------------------------------------------------------
int vtkCVTFilter::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataObject* input = vtkDataObject::GetData(inputVector[0], 0);
  vtkPointSet* initialSites = vtkPointSet::GetData(inputVector[1], 0);
  vtkDataObject* cells = cellsOutputFor(outputVector, vtkCVTProblem::kindOf(input));
  vtkPolyData* sites = vtkPolyData::GetData(outputVector, SitesPort);
  vtkTable* history = vtkTable::GetData(outputVector, HistoryPort);
  if (!cells || !sites || !history)
  {
    vtkErrorMacro("the outputs were not created");
    return 0;
  }

  auto fail = [&](const char* what) {
    vtkErrorMacro(<< what);
    cells->Initialize();
    sites->Initialize();
    history->Initialize();
    return 0;
  };

  this->CurrentIteration = -1; // no iteration of this update yet
  this->CurrentEnergy = 0.0;
  this->CurrentGradientNorm = 0.0;
  this->EffectiveGradientTolerance = 0.0;
  try
  {
    if (!initialSites && this->NumberOfSites < 1)
    {
      throw cvt::InvalidSitesError(
        "NumberOfSites must be >= 1, got " + std::to_string(this->NumberOfSites));
    }

    // The domain (planar or volume) with its density; everything below is
    // the same for both.
    const std::unique_ptr<vtkCVTProblem> problem = vtkCVTProblem::New(
      input, this->DensityArrayName, this->DensityFunction, this->DensitySubdivisions,
      this->RepairLoops != 0);
    const std::string warning = problem->domainWarning();
    if (!warning.empty())
    {
      vtkWarningMacro(<< warning);
    }
    Eigen::VectorXd x = problem->initialSites(initialSites, this->NumberOfSites, this->RandomSeed);
    cvt::Objective& objective = problem->objective(x.size() / problem->dimension());

    // The stopping rule in the domain's units (see ToleranceMode).
    const ToleranceScale scale = this->ToleranceMode == SCALED_TOLERANCE
      ? scaleOf(*problem, objective, x)
      : ToleranceScale();
    cvt::MethodParameters parameters;
    parameters.LBFGSMemory = this->LBFGSMemory;
    parameters.HessianUpdatePeriod = this->HessianUpdatePeriod;
    parameters.LloydNewtonSwitchTolerance =
      finiteProduct(this->LloydNewtonSwitchTolerance, scale.SquaredLength);
    parameters.MaximumIterations = this->MaximumNumberOfIterations;
    parameters.GradientTolerance = finiteProduct(this->GradientTolerance, scale.Gradient);
    this->EffectiveGradientTolerance = parameters.GradientTolerance;
    std::unique_ptr<cvt::Optimizer> optimizer =
      cvt::makeOptimizer(static_cast<cvt::Method>(this->Method), parameters);

    const int maximum = this->MaximumNumberOfIterations;
    optimizer->setIterationCallback([this, maximum](const cvt::IterationRecord& row) {
      this->CurrentIteration = row.Iteration;
      this->CurrentEnergy = row.Energy;
      this->CurrentGradientNorm = row.GradientNorm;
      char text[96];
      std::snprintf(text, sizeof(text), "CVT iteration %d: F = %.6e, |grad F| = %.3e",
        row.Iteration, row.Energy, row.GradientNorm);
      this->SetProgressText(text);
      this->UpdateProgress(maximum > 0 ? static_cast<double>(row.Iteration) / maximum : 1.0);
      return this->GetAbortExecute() == 0;
    });

    const cvt::OptimizationResult result = optimizer->minimize(objective, x);

    // One evaluation at the returned sites, so that every output describes
    // exactly them (the optimizer's last evaluation may be a trial point).
    Eigen::VectorXd gradient;
    const double energy = objective.evaluate(x, gradient);

    problem->fillCells(cells);
    problem->fillSites(x, gradient, sites);
    vtkCVTConversion::fillHistory(result.History, history);
    vtkCVTConversion::addSummary(
      energy, gradient.norm(), result, optimizer->name().c_str(), cells->GetFieldData());
    vtkNew<vtkDoubleArray> tolerance;
    tolerance->SetName("EffectiveGradientTolerance");
    tolerance->InsertNextValue(this->EffectiveGradientTolerance);
    cells->GetFieldData()->AddArray(tolerance);
    if (this->ComputeStability && objective.hasHessian())
    {
      // A local minimum of F (stable CVT) or a saddle (paper Definition 2).
      const cvt::StabilityReport stability = cvt::analyzeStability(objective, x);
      vtkNew<vtkDoubleArray> eigenvalue;
      eigenvalue->SetName("SmallestHessianEigenvalue");
      eigenvalue->InsertNextValue(stability.SmallestEigenvalue);
      cells->GetFieldData()->AddArray(eigenvalue);
      vtkNew<vtkIntArray> stable;
      stable->SetName("IsStable");
      stable->InsertNextValue(stability.isStable() ? 1 : 0);
      cells->GetFieldData()->AddArray(stable);
    }
  }
  catch (const cvt::Error& e)
  {
    return fail(e.what());
  }
  catch (const std::bad_alloc&)
  {
    return fail("out of memory (is NumberOfSites sensible?)");
  }
  catch (const std::exception& e)
  {
    return fail((std::string("unexpected error: ") + e.what()).c_str());
  }
  return 1;
}

//------------------------------------------------------------------------------
void vtkCVTFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Method: " << this->GetMethodAsString() << "\n";
  os << indent << "NumberOfSites: " << this->NumberOfSites << "\n";
  os << indent << "RandomSeed: " << this->RandomSeed << "\n";
  os << indent << "MaximumNumberOfIterations: " << this->MaximumNumberOfIterations << "\n";
  os << indent << "GradientTolerance: " << this->GradientTolerance << "\n";
  os << indent << "ToleranceMode: " << this->GetToleranceModeAsString() << "\n";
  os << indent << "EffectiveGradientTolerance: " << this->EffectiveGradientTolerance << "\n";
  os << indent << "LBFGSMemory: " << this->LBFGSMemory << "\n";
  os << indent << "HessianUpdatePeriod: " << this->HessianUpdatePeriod << "\n";
  os << indent << "LloydNewtonSwitchTolerance: " << this->LloydNewtonSwitchTolerance << "\n";
  os << indent << "ComputeStability: " << (this->ComputeStability ? "On" : "Off") << "\n";
  os << indent << "DensityFunction: ";
  if (this->DensityFunction)
  {
    os << "\n";
    this->DensityFunction->PrintSelf(os, indent.GetNextIndent());
  }
  else
  {
    os << "(none)\n";
  }
  os << indent << "DensitySubdivisions: " << this->DensitySubdivisions << "\n";
  os << indent << "RepairLoops: " << (this->RepairLoops ? "On" : "Off") << "\n";
  os << indent << "DensityArrayName: "
     << (this->DensityArrayName ? this->DensityArrayName : "(none)") << "\n";
}
