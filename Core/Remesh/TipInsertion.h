// Fixed sites at sharp tips put back into the restricted Delaunay
// triangulation.
//
// At a tip where feature lines meet at sharp angles (a tetrahedron's
// corner: 45, 45 and 60 degrees), the bisector of the fixed tip site T and
// the nearest site E_1 on one line can cut all the faces around T before
// the bisectors with the nearest sites E_2, E_3 on the other lines do: in
// the face between lines 1 and 2 that happens when the triangle (T, E_1,
// E_2) is obtuse, i.e. |TE_1| < |TE_2| cos(angle at T). T's cell then meets
// only E_1's, no three cells meet on it, and T is in no triangle; the
// triangulation caps the tip with the triangle (E_1, E_2, E_3) instead (in
// one orientation, or in both when those three cells meet on two faces,
// which leaves a hole there). The remesh must keep the tip: the cap
// (a, b, c), oriented like the input surface at T, is replaced by the fan
// (a, b, T), (b, c, T), (c, a, T), which keeps the orientation and the
// manifold, and whose triangles lie in the faces around the tip.
#ifndef CVT_REMESH_TIPINSERTION_H
#define CVT_REMESH_TIPINSERTION_H

#include "Domain/ConstraintCurves.h"
#include "Sampling/SurfaceSites.h"

#include <array>
#include <vector>

namespace cvt
{

/// For every fixed site at a vertex of `curves` that is in none of the
/// oriented triples `duals` (RestrictedVoronoiSurface::dualTriangles): when
/// the triples on the nearest sites of the curves through that vertex are
/// one triangle (in one or both orientations), it is replaced by the fan
/// around the fixed site as described above.
/// Returns the number of sites put back.
long long insertIsolatedTips(
  const SurfaceSites& sites, const ConstraintCurves& curves, std::vector<std::array<int, 3>>& duals);

} // namespace cvt

#endif
