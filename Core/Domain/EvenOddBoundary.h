// The boundary of the even-odd region of closed polylines that may cross
// themselves and each other, run along each other or touch an edge at a
// vertex: the rings GIS exports and rounded coordinates produce. A point is
// in the region when a ray from it crosses the rings an odd number of times;
// an edge covered twice (two islands sharing a coast, a ring going out and
// back) bounds nothing. This is the reading of invalid rings that GIS
// tools use (OGC "make valid" with the even-odd rule).
//
// Computed with a CGAL constrained triangulation of the rings (exact
// predicates; crossings become vertices, at the crossing point rounded to
// doubles); the faces are labelled by the parity of the covered edges
// crossed on the way from outside, and the boundary is walked around the
// odd faces. The loops it returns meet at most at vertices and never cross
// there, so PolygonDomain accepts them unless the rounding of a crossing
// point made a new crossing (which it then names).
#ifndef CVT_DOMAIN_EVENODDBOUNDARY_H
#define CVT_DOMAIN_EVENODDBOUNDARY_H

#include "Domain/PolygonDomain.h"

#include <vector>

namespace cvt
{

struct EvenOddBoundary
{
  /// Simple loops with the region on their left (outer boundaries
  /// counter-clockwise, holes clockwise); a loop may pass a vertex twice
  /// where the region pinches.
  std::vector<PolygonLoop> Loops;
  int CrossingVertices = 0; ///< vertices made where edges cross (not given)
  int CancelledEdges = 0;   ///< edges covered an even number of times (at least twice)
};

/// Throws InvalidDomainError for non-finite coordinates and for rings
/// whose even-odd region is empty.
EvenOddBoundary evenOddBoundary(const std::vector<PolygonLoop>& rings);

} // namespace cvt

#endif
