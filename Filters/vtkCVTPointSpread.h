// How far a point set is from lying in a plane (private to the module, not
// wrapped; header-only, so that the cvt command line shares it): the
// filter orders its "neither planar nor closed" message by it, the command
// line checks that a domain suits the command asked for.
#ifndef vtkCVTPointSpread_h
#define vtkCVTPointSpread_h

#include "vtkMath.h"
#include "vtkPointSet.h"

#include <algorithm>
#include <cmath>

namespace vtkCVTPointSpread
{

/// The smallest principal extent of the points relative to the largest
/// (square roots of the covariance's eigenvalues): 0 for points in one
/// plane, about 1 for a ball.
inline double relativeThickness(vtkPointSet* points)
{
  const vtkIdType n = points->GetNumberOfPoints();
  double mean[3] = { 0, 0, 0 };
  for (vtkIdType i = 0; i < n; ++i)
  {
    const double* p = points->GetPoint(i);
    for (int a = 0; a < 3; ++a)
    {
      mean[a] += p[a] / static_cast<double>(n);
    }
  }
  double row0[3] = { 0, 0, 0 }, row1[3] = { 0, 0, 0 }, row2[3] = { 0, 0, 0 };
  double* covariance[3] = { row0, row1, row2 };
  for (vtkIdType i = 0; i < n; ++i)
  {
    const double* p = points->GetPoint(i);
    for (int a = 0; a < 3; ++a)
    {
      for (int b = 0; b < 3; ++b)
      {
        covariance[a][b] += (p[a] - mean[a]) * (p[b] - mean[b]);
      }
    }
  }
  double eigenvalues[3], v0[3], v1[3], v2[3];
  double* eigenvectors[3] = { v0, v1, v2 };
  vtkMath::Jacobi(covariance, eigenvalues, eigenvectors); // sorted, largest first
  return eigenvalues[0] > 0.0 ? std::sqrt(std::max(eigenvalues[2], 0.0) / eigenvalues[0]) : 0.0;
}

} // namespace vtkCVTPointSpread

#endif
