// Quality figures of a triangle mesh, for remeshing tests and reports.
//
// Angles and vertex valences describe how isotropic the triangles are
// (equilateral: every angle 60 degrees, every interior vertex of valence
// 6); the two-sided Hausdorff distance says how far the remesh strays from
// the input surface.
#ifndef CVT_REMESH_MESHQUALITY_H
#define CVT_REMESH_MESHQUALITY_H

#include "Domain/SurfaceDomain.h"

#include <vector>

namespace cvt
{

struct MeshQuality
{
  long long Vertices = 0;  ///< vertices used by some triangle
  long long Triangles = 0;
  double MinimumAngle = 0.0;          ///< smallest angle of any triangle, degrees
  double MeanMinimumAngle = 0.0;      ///< mean over triangles of their smallest angle
  double FractionBelow30 = 0.0;       ///< triangles whose smallest angle is below 30 degrees
  double InteriorValence6 = 0.0;      ///< interior vertices (not on a boundary edge) of valence 6
  long long InteriorVertices = 0;
};

/// Angles and valences of the triangles (indices into `points`).
MeshQuality measureMeshQuality(const std::vector<Point3>& points, const std::vector<Triangle>& triangles);

/// Two-sided Hausdorff distance max(sup_a d(a, B), sup_b d(b, A)), estimated
/// on sample points of each surface: on each triangle the points of a
/// barycentric grid with `subdivisions` steps per edge (corners included;
/// edge midpoints too when even), each projected on the other surface (AABB
/// tree). A lower bound that converges as the grid is refined.
double hausdorffDistance(const SurfaceDomain& a, const SurfaceDomain& b, int subdivisions = 4);

} // namespace cvt

#endif
