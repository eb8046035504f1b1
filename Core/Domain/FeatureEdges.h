// Feature edges of a triangle surface: the sharp creases a remesh must keep.
//
// An interior edge is a feature edge when the angle between the normals of
// its two triangles (pi minus the dihedral angle: 0 where the surface is
// flat, 90 degrees at a cube's edge) exceeds the feature angle, as in
// vtkFeatureEdges' FeatureAngle. Boundary edges are not feature edges
// here: they are the boundary loops (SurfaceDomain::boundaryLoops).
#ifndef CVT_DOMAIN_FEATUREEDGES_H
#define CVT_DOMAIN_FEATUREEDGES_H

#include "Domain/SurfaceDomain.h"

#include <array>
#include <vector>

namespace cvt
{

/// The angle (radians, in [0, pi]) between the normals of the triangles on
/// either side of edge k (corner k to k + 1) of triangle t; 0 on the boundary.
double normalAngle(const SurfaceDomain& domain, int t, int k);

/// The interior edges whose normal angle exceeds `featureAngle` radians, as
/// (triangle, corner) pairs, once each (from the triangle of lower index),
/// by increasing triangle and corner. None when featureAngle is 0. Throws
/// InvalidArgumentError unless 0 <= featureAngle <= pi.
std::vector<std::array<int, 2>> featureEdges(const SurfaceDomain& domain, double featureAngle);

} // namespace cvt

#endif
