// Helpers of the vtkCVTFilter tests: domains as vtkPolyData, an observer that
// captures error messages, and checks shared by several tests.
#ifndef CVTFilterTestUtilities_h
#define CVTFilterTestUtilities_h

#include "vtkCellArray.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkTable.h"

#include <array>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace cvttest
{

using Point = std::array<double, 2>;
using Loop = std::vector<Point>;
/// Maps plane coordinates to space (the identity into z = 0 by default).
using Embedding = std::function<std::array<double, 3>(const Point&)>;

inline std::array<double, 3> inXY(const Point& p)
{
  return { p[0], p[1], 0.0 };
}

/// A rigid motion taking z = 0 to a tilted plane through (1, -2, 3): rotation
/// by 0.7 rad about the axis (1, 2, 2)/3.
inline std::array<double, 3> inTiltedPlane(const Point& p)
{
  const double a[3] = { 1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0 };
  const double c = std::cos(0.7), s = std::sin(0.7);
  const double v[3] = { p[0], p[1], 0.0 };
  const double dot = a[0] * v[0] + a[1] * v[1] + a[2] * v[2];
  const double cross[3] = { a[1] * v[2] - a[2] * v[1], a[2] * v[0] - a[0] * v[2],
    a[0] * v[1] - a[1] * v[0] };
  std::array<double, 3> r;
  const double t[3] = { 1.0, -2.0, 3.0 };
  for (int k = 0; k < 3; ++k)
  {
    r[k] = v[k] * c + cross[k] * s + a[k] * dot * (1.0 - c) + t[k];
  }
  return r;
}

/// One polygon cell per loop (double-precision points).
inline vtkSmartPointer<vtkPolyData> polygons(
  const std::vector<Loop>& loops, const Embedding& embed = inXY)
{
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> polys;
  for (const Loop& loop : loops)
  {
    polys->InsertNextCell(static_cast<vtkIdType>(loop.size()));
    for (const Point& p : loop)
    {
      polys->InsertCellPoint(points->InsertNextPoint(embed(p).data()));
    }
  }
  pd->SetPoints(points);
  pd->SetPolys(polys);
  return pd;
}

/// One closed polyline per loop (first point repeated at the end).
inline vtkSmartPointer<vtkPolyData> polylines(
  const std::vector<Loop>& loops, const Embedding& embed = inXY)
{
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> lines;
  for (const Loop& loop : loops)
  {
    const vtkIdType first = points->GetNumberOfPoints();
    lines->InsertNextCell(static_cast<vtkIdType>(loop.size() + 1));
    for (const Point& p : loop)
    {
      lines->InsertCellPoint(points->InsertNextPoint(embed(p).data()));
    }
    lines->InsertCellPoint(first);
  }
  pd->SetPoints(points);
  pd->SetLines(lines);
  return pd;
}

/// Every loop as separate 2-point line cells, in scrambled order.
inline vtkSmartPointer<vtkPolyData> segments(const std::vector<Loop>& loops)
{
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  std::vector<std::array<vtkIdType, 2>> edges;
  for (const Loop& loop : loops)
  {
    const vtkIdType first = points->GetNumberOfPoints();
    for (const Point& p : loop)
    {
      points->InsertNextPoint(p[0], p[1], 0.0);
    }
    const vtkIdType n = static_cast<vtkIdType>(loop.size());
    for (vtkIdType k = 0; k < n; ++k)
    {
      edges.push_back({ first + (k + 1) % n, first + k });
    }
  }
  vtkNew<vtkCellArray> lines;
  // Interleave from both ends: 0, n-1, 1, n-2, ...
  std::size_t lo = 0, hi = edges.size();
  bool front = true;
  while (lo < hi)
  {
    const auto& e = front ? edges[lo++] : edges[--hi];
    front = !front;
    lines->InsertNextCell(2, e.data());
  }
  pd->SetPoints(points);
  pd->SetLines(lines);
  return pd;
}

/// The square [x0, x0 + size]^2 as a counter-clockwise loop.
inline Loop square(double x0, double y0, double size)
{
  return { { x0, y0 }, { x0 + size, y0 }, { x0 + size, y0 + size }, { x0, y0 + size } };
}

/// A k x k grid of points at the cell centres of [0, size]^2 (an exact CVT).
inline vtkSmartPointer<vtkPolyData> gridSites(
  int k, double size, const Embedding& embed = inXY)
{
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  const double h = size / k;
  for (int j = 0; j < k; ++j)
  {
    for (int i = 0; i < k; ++i)
    {
      points->InsertNextPoint(embed({ (i + 0.5) * h, (j + 0.5) * h }).data());
    }
  }
  pd->SetPoints(points);
  return pd;
}

/// Captures the messages of ErrorEvent (and optionally WarningEvent) of the
/// objects it observes, instead of printing them.
class ErrorObserver : public vtkCommand
{
public:
  static ErrorObserver* New() { return new ErrorObserver; }

  void Execute(vtkObject*, unsigned long event, void* callData) override
  {
    const std::string text = callData ? static_cast<const char*>(callData) : "";
    if (event == vtkCommand::ErrorEvent)
    {
      Errors.push_back(text);
    }
    else if (event == vtkCommand::WarningEvent)
    {
      Warnings.push_back(text);
    }
  }

  void observe(vtkObject* object)
  {
    object->AddObserver(vtkCommand::ErrorEvent, this);
    object->AddObserver(vtkCommand::WarningEvent, this);
  }

  /// All error messages, one per line.
  std::string errorText() const
  {
    std::string all;
    for (const std::string& e : Errors)
    {
      all += e + "\n";
    }
    return all;
  }

  void clear()
  {
    Errors.clear();
    Warnings.clear();
  }

  std::vector<std::string> Errors;
  std::vector<std::string> Warnings;
};

/// Sum of a one-component array.
inline double sum(vtkDataArray* a)
{
  double s = 0.0;
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
  {
    s += a->GetTuple1(i);
  }
  return s;
}

/// Signed area of a planar polygon cell measured in its own plane (Newell).
inline double polygonArea(vtkPolyData* pd, vtkIdType cell)
{
  vtkIdType n;
  const vtkIdType* ids;
  pd->GetCellPoints(cell, n, ids);
  double normal[3] = { 0, 0, 0 };
  for (vtkIdType k = 0; k < n; ++k)
  {
    double a[3], b[3];
    pd->GetPoint(ids[k], a);
    pd->GetPoint(ids[(k + 1) % n], b);
    normal[0] += (a[1] - b[1]) * (a[2] + b[2]);
    normal[1] += (a[2] - b[2]) * (a[0] + b[0]);
    normal[2] += (a[0] - b[0]) * (a[1] + b[1]);
  }
  return 0.5 * std::sqrt(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]);
}

} // namespace cvttest

#endif
