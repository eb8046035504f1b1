#include "vtkCCVTRemesher.h"
#include "vtkCVTFaceTriangulation.h"
#include "vtkCVTInputArrays.h"
#include "vtkCVTOutputArrays.h"

#include "vtkCVTConversion.h"

#include "Common/Errors.h"
#include "Remesh/SurfaceRemesher.h"

#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPointSet.h"
#include "vtkPolyData.h"
#include "vtkStringArray.h"
#include "vtkTable.h"

#include <cstdio>
#include <cmath>
#include <exception>
#include <new>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkCCVTRemesher);

namespace
{
enum OutputPort
{
  RemeshPort = 0,
  CellsPort = 1,
  HistoryPort = 2
};

// The input's polygons and strips as triangles (input point ids).
struct InputSurface
{
  std::vector<cvt::Point3> Points;
  std::vector<cvt::Triangle> Triangles;
};

InputSurface readSurface(vtkPolyData* input)
{
  if (!input || input->GetNumberOfPoints() == 0)
  {
    throw cvt::InvalidDomainError("the input surface is empty (no points)");
  }
  const vtkIdType polys = input->GetNumberOfPolys(), strips = input->GetNumberOfStrips();
  if (polys + strips == 0)
  {
    std::string what = "the input has no polygons";
    if (input->GetNumberOfLines() > 0 || input->GetNumberOfVerts() > 0)
    {
      what += " (only " + std::to_string(input->GetNumberOfLines()) + " lines and " +
        std::to_string(input->GetNumberOfVerts()) + " vertices): a surface of triangles is needed";
    }
    throw cvt::InvalidDomainError(what);
  }
  InputSurface s;
  const vtkIdType n = input->GetNumberOfPoints();
  s.Points.resize(static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    input->GetPoint(i, s.Points[i].data());
  }
  const auto addTriangle = [&](vtkIdType a, vtkIdType b, vtkIdType c) {
    s.Triangles.push_back({ static_cast<int>(a), static_cast<int>(b), static_cast<int>(c) });
  };
  vtkCVTFaceTriangulation faces;
  auto it = vtk::TakeSmartPointer(input->GetPolys()->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
  {
    vtkIdType size;
    const vtkIdType* ids;
    it->GetCurrentCell(size, ids);
    for (vtkIdType k = 0; k < size; ++k)
    {
      if (ids[k] < 0 || ids[k] >= n)
      {
        throw cvt::InvalidDomainError("polygon " + std::to_string(it->GetCurrentCellId()) +
          " refers to point " + std::to_string(ids[k]) + ", but there are " + std::to_string(n));
      }
    }
    if (size < 3)
    {
      continue; // a degenerate polygon covers no area
    }
    if (size == 3)
    {
      addTriangle(ids[0], ids[1], ids[2]);
      continue;
    }
    for (const std::array<int, 3>& t : faces.triangulate(input->GetPoints(), ids, size, it->GetCurrentCellId()))
    {
      addTriangle(ids[t[0]], ids[t[1]], ids[t[2]]);
    }
  }
  auto strip = vtk::TakeSmartPointer(input->GetStrips()->NewIterator());
  for (strip->GoToFirstCell(); !strip->IsDoneWithTraversal(); strip->GoToNextCell())
  {
    vtkIdType size;
    const vtkIdType* ids;
    strip->GetCurrentCell(size, ids);
    for (vtkIdType k = 0; k + 2 < size; ++k)
    {
      // Strips alternate orientation.
      if (k % 2 == 0)
      {
        addTriangle(ids[k], ids[k + 1], ids[k + 2]);
      }
      else
      {
        addTriangle(ids[k + 1], ids[k], ids[k + 2]);
      }
    }
  }
  return s;
}

cvt::Density readDensity(vtkPolyData* input, const cvt::SurfaceDomain& domain, const char* name)
{
  if (!name || !*name)
  {
    return cvt::Density();
  }
  vtkDataArray* array = vtkCVTInputArrays::densityArray(input, name);
  std::vector<double> values(static_cast<std::size_t>(array->GetNumberOfTuples()));
  for (vtkIdType i = 0; i < array->GetNumberOfTuples(); ++i)
  {
    values[static_cast<std::size_t>(i)] = vtkCVTInputArrays::densityValue(array, name, i);
  }
  return cvt::Density::piecewiseLinear(domain.valuesFromInput(values));
}

void fillRemesh(const cvt::SurfaceRemeshResult& r, vtkPolyData* output)
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  const vtkIdType n = static_cast<vtkIdType>(r.Sites.size());
  points->SetNumberOfPoints(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    points->SetPoint(i, r.Sites.Positions.data() + 3 * i);
  }
  vtkNew<vtkCellArray> triangles;
  triangles->AllocateExact(static_cast<vtkIdType>(r.Triangles.size()), 3 * static_cast<vtkIdType>(r.Triangles.size()));
  for (const cvt::Triangle& t : r.Triangles)
  {
    const vtkIdType ids[3] = { t[0], t[1], t[2] };
    triangles->InsertNextCell(3, ids);
  }
  vtkNew<vtkDoubleArray> mass;
  mass->SetName("Mass");
  mass->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    mass->SetValue(i, r.Masses[i]);
  }
  output->SetPoints(points);
  output->SetPolys(triangles);
  output->GetPointData()->AddArray(mass);
}

void fillCells(const std::vector<cvt::RestrictedVoronoiSurface::CellPiece>& pieces, vtkPolyData* output)
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> polygons;
  const vtkIdType count = static_cast<vtkIdType>(pieces.size());
  vtkCVTOutputArrays::CellArrays arrays(count);
  std::vector<vtkIdType> ids;
  for (vtkIdType c = 0; c < count; ++c)
  {
    const cvt::RestrictedVoronoiSurface::CellPiece& p = pieces[static_cast<std::size_t>(c)];
    ids.clear();
    for (const cvt::Point3& q : p.Vertices)
    {
      ids.push_back(points->InsertNextPoint(q.data()));
    }
    polygons->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
    arrays.set(c, p.Site, p.Mass, p.Centroid, p.Energy);
  }
  output->SetPoints(points);
  output->SetPolys(polygons);
  arrays.addTo(output);
}
} // namespace

//------------------------------------------------------------------------------
vtkCCVTRemesher::vtkCCVTRemesher()
  : Method(LBFGS)
  , NumberOfSites(1000)
  , UseInputVerticesAsSites(0)
  , RandomSeed(0)
  , MaximumNumberOfIterations(100)
  , GradientTolerance(0.0)
  , RelativeGradientTolerance(1e-3)
  , LBFGSMemory(7)
  , DensityArrayName(nullptr)
  , CornerAngle(45.0)
  , FeatureAngle(45.0)
  , CurrentIteration(-1)
  , CurrentEnergy(0.0)
  , CurrentGradientNorm(0.0)
{
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(3);
}

//------------------------------------------------------------------------------
vtkCCVTRemesher::~vtkCCVTRemesher()
{
  this->SetDensityArrayName(nullptr);
}

//------------------------------------------------------------------------------
const char* vtkCCVTRemesher::GetMethodAsString()
{
  return this->Method == LLOYD ? "Lloyd" : "LBFGS";
}

//------------------------------------------------------------------------------
void vtkCCVTRemesher::SetInitialSitesConnection(vtkAlgorithmOutput* output)
{
  this->SetInputConnection(1, output);
}

//------------------------------------------------------------------------------
void vtkCCVTRemesher::SetInitialSitesData(vtkDataObject* sites)
{
  this->SetInputData(1, sites);
}

//------------------------------------------------------------------------------
vtkPolyData* vtkCCVTRemesher::GetCellsOutput()
{
  return vtkPolyData::SafeDownCast(this->GetOutputDataObject(CellsPort));
}

//------------------------------------------------------------------------------
vtkTable* vtkCCVTRemesher::GetHistoryOutput()
{
  return vtkTable::SafeDownCast(this->GetOutputDataObject(HistoryPort));
}

//------------------------------------------------------------------------------
int vtkCCVTRemesher::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 0)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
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
int vtkCCVTRemesher::FillOutputPortInformation(int port, vtkInformation* info)
{
  if (port == HistoryPort)
  {
    info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkTable");
    return 1;
  }
  return this->Superclass::FillOutputPortInformation(port, info);
}

//------------------------------------------------------------------------------
int vtkCCVTRemesher::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0], 0);
  vtkPointSet* initialSites = vtkPointSet::GetData(inputVector[1], 0);
  vtkPolyData* remesh = vtkPolyData::GetData(outputVector, RemeshPort);
  vtkPolyData* cells = vtkPolyData::GetData(outputVector, CellsPort);
  vtkTable* history = vtkTable::GetData(outputVector, HistoryPort);
  if (!remesh || !cells || !history)
  {
    vtkErrorMacro("the outputs were not created");
    return 0;
  }
  const auto fail = [&](const std::string& what) {
    vtkErrorMacro(<< what);
    remesh->Initialize();
    cells->Initialize();
    history->Initialize();
    return 0;
  };

  this->CurrentIteration = -1; // no iteration of this update yet
  this->CurrentEnergy = 0.0;
  this->CurrentGradientNorm = 0.0;
  try
  {
    const InputSurface surface = readSurface(input);
    const cvt::SurfaceDomain domain = cvt::SurfaceDomain::fromTriangles(surface.Points, surface.Triangles);
    const cvt::Density density = readDensity(input, domain, this->DensityArrayName);

    cvt::SurfaceRemeshParameters parameters;
    if (initialSites)
    {
      parameters.Initial = cvt::SurfaceRemeshParameters::InitialSites::Given;
      const vtkIdType n = vtkCVTInputArrays::initialSiteCount(initialSites);
      parameters.GivenSites.resize(3 * n);
      for (vtkIdType i = 0; i < n; ++i)
      {
        parameters.GivenSites.segment<3>(3 * i) = vtkCVTInputArrays::initialSite(initialSites, i);
      }
    }
    else if (this->UseInputVerticesAsSites)
    {
      parameters.Initial = cvt::SurfaceRemeshParameters::InitialSites::MeshVertices;
    }
    else
    {
      if (this->NumberOfSites < 1)
      {
        throw cvt::InvalidSitesError(
          "NumberOfSites must be >= 1, got " + std::to_string(this->NumberOfSites));
      }
      parameters.NumberOfSites = this->NumberOfSites;
    }
    parameters.RandomSeed = this->RandomSeed;
    parameters.CornerDefect = this->CornerAngle * M_PI / 180.0;
    if (!(this->FeatureAngle >= 0.0 && this->FeatureAngle <= 180.0))
    {
      throw cvt::InvalidArgumentError("FeatureAngle must be between 0 and 180 degrees (0: no "
                                      "feature lines), got " +
        std::to_string(this->FeatureAngle));
    }
    parameters.FeatureAngle = this->FeatureAngle * M_PI / 180.0;
    parameters.TheMethod = this->Method == LLOYD ? cvt::Method::Lloyd : cvt::Method::LBFGS;
    parameters.LBFGSMemory = this->LBFGSMemory;
    parameters.MaximumIterations = this->MaximumNumberOfIterations;
    parameters.GradientTolerance = this->GradientTolerance;
    parameters.RelativeGradientTolerance = this->RelativeGradientTolerance;
    parameters.KeepCells = true;

    const int maximum = std::max(1, this->MaximumNumberOfIterations);
    const cvt::SurfaceRemeshResult result =
      cvt::remeshSurface(domain, density, parameters, [this, maximum](const cvt::IterationRecord& row) {
        this->CurrentIteration = row.Iteration;
        this->CurrentEnergy = row.Energy;
        this->CurrentGradientNorm = row.GradientNorm;
        char text[96];
        std::snprintf(text, sizeof(text), "CVT remesh iteration %d: F = %.6e, |grad F| = %.3e",
          row.Iteration, row.Energy, row.GradientNorm);
        this->SetProgressText(text);
        this->UpdateProgress(std::min(1.0, static_cast<double>(row.Iteration) / maximum));
        return this->GetAbortExecute() == 0;
      });

    fillRemesh(result, remesh);
    fillCells(result.Cells, cells);
    vtkCVTConversion::fillHistory(result.Optimization.History, history);
    vtkCVTConversion::addSummary(result.Energy, result.Gradient.norm(), result.Optimization,
      result.OptimizerName.c_str(), remesh->GetFieldData());
    vtkNew<vtkStringArray> report;
    report->SetName("MeshReport");
    report->InsertNextValue(result.Mesh.describe());
    remesh->GetFieldData()->AddArray(report);
    for (const auto& [name, value] :
      { std::make_pair("FeatureLines", result.FeatureLines), std::make_pair("FixedSites", result.FixedSites) })
    {
      vtkNew<vtkIdTypeArray> count;
      count->SetName(name);
      count->InsertNextValue(static_cast<vtkIdType>(value));
      remesh->GetFieldData()->AddArray(count);
    }
    const std::string cleaning = domain.report().describe();
    if (!cleaning.empty())
    {
      vtkWarningMacro(<< "input surface: " << cleaning);
    }
    if (result.NoisyFixedSites > 0)
    {
      vtkWarningMacro(<< "the surface's corners and " << result.NoisyFeatureLines
                      << " feature lines would fix " << result.NoisyFixedSites << " of the "
                      << result.Sites.size()
                      << " sites: taken for noise (a scanned or marching-cubes staircase), not "
                         "creases, and left out; a larger FeatureAngle and CornerAngle, or more "
                         "sites, keep the sharpest ones");
    }
    if (!result.Mesh.isManifold())
    {
      vtkWarningMacro(<< "the remesh is not a manifold (" << result.Mesh.describe()
                      << "): more sites may be needed for this surface");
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
    return fail(std::string("unexpected error: ") + e.what());
  }
  return 1;
}

//------------------------------------------------------------------------------
void vtkCCVTRemesher::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Method: " << this->GetMethodAsString() << "\n";
  os << indent << "NumberOfSites: " << this->NumberOfSites << "\n";
  os << indent << "UseInputVerticesAsSites: " << (this->UseInputVerticesAsSites ? "On" : "Off") << "\n";
  os << indent << "RandomSeed: " << this->RandomSeed << "\n";
  os << indent << "MaximumNumberOfIterations: " << this->MaximumNumberOfIterations << "\n";
  os << indent << "GradientTolerance: " << this->GradientTolerance << "\n";
  os << indent << "RelativeGradientTolerance: " << this->RelativeGradientTolerance << "\n";
  os << indent << "LBFGSMemory: " << this->LBFGSMemory << "\n";
  os << indent << "DensityArrayName: "
     << (this->DensityArrayName ? this->DensityArrayName : "(none)") << "\n";
  os << indent << "CornerAngle: " << this->CornerAngle << "\n";
  os << indent << "FeatureAngle: " << this->FeatureAngle << "\n";
}
