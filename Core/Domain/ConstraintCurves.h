// The curves that sites on a surface are constrained to, and the vertices
// where sites are fixed.
//
// A remesh keeps a curve when sites sit on it and move only along it: their
// restricted Voronoi cells then split the curve among them, and consecutive
// sites along it become mesh edges. Two kinds of curve share this machinery
// (the objective, the samplers and the remesher treat them alike):
//  - the boundary loops of an open surface (curve l is
//    SurfaceDomain::boundaryLoops()[l]), so that holes stay holes;
//  - feature lines, the sharp creases (Domain/FeatureEdges.h) chained into
//    polylines, so that the remesh does not cut them.
// A feature line runs between fixed vertices: the given corners (e.g.
// Sampling/SurfaceSites.h surfaceCorners) and the vertices where the
// feature edges do not continue one line (a number of feature edges other
// than two: junctions, such as a cube's corners, and dead ends), or where a
// feature line meets the boundary. A feature line through no fixed vertex
// (a crease around a cylinder's cap) is a closed curve.
//
// Closest points on each feature line come from a CGAL AABB tree over its
// segments (double arithmetic), as SurfaceProjection's do on the boundary
// loops (which SurfaceDomain::closestBoundaryPoint answers here).
#ifndef CVT_DOMAIN_CONSTRAINTCURVES_H
#define CVT_DOMAIN_CONSTRAINTCURVES_H

#include "Domain/SurfaceDomain.h"

#include <memory>
#include <vector>

namespace cvt
{

/// A point of a constraint curve, on segment Segment (from curve vertex
/// Segment to the next), at arc length ArcLength from the curve's first vertex.
struct CurvePoint
{
  Point3 Position = Point3::Zero();
  int Curve = -1;
  int Segment = -1;
  double ArcLength = 0.0;
};

class ConstraintCurves
{
public:
  /// The boundary loops of `domain` only, no fixed vertex.
  explicit ConstraintCurves(const SurfaceDomain& domain);

  /// The boundary loops, then the feature lines of `featureAngle` radians
  /// (0: none; FeatureEdges.h) between the fixed vertices, which are
  /// `corners` (domain vertex indices) and the feature lines' junctions and
  /// ends. Lines shorter than `minimumLength` that are closed or end in the
  /// open (no other line, corner or boundary there) are not kept (a sampling that coarse cannot
  /// follow them, and on a coarsely triangulated smooth surface they are a
  /// few sharp edges, not creases); short lines between junctions are part
  /// of a crease network and stay. Throws
  /// InvalidArgumentError for a feature angle outside [0, pi], a corner that
  /// is not a vertex or a negative minimum length.
  ConstraintCurves(const SurfaceDomain& domain, double featureAngle,
    const std::vector<int>& corners, double minimumLength = 0.0);

  ConstraintCurves(const ConstraintCurves&);
  ConstraintCurves& operator=(const ConstraintCurves&);
  ~ConstraintCurves();

  int size() const;
  int numberOfBoundaryLoops() const;
  bool isBoundaryLoop(int curve) const { return curve < numberOfBoundaryLoops(); }
  /// Boundary loops and closed feature lines; an open feature line ends at
  /// its first and last vertex, both fixed.
  bool isClosed(int curve) const;
  /// The vertex sequence (a closed curve's closing segment is implied).
  const std::vector<int>& vertices(int curve) const;
  int numberOfSegments(int curve) const;
  double length(int curve) const;
  /// Arc length at each curve vertex from the first: numberOfSegments + 1 values.
  const std::vector<double>& arcLengths(int curve) const;
  /// The point at arc length s (0 <= s <= length) of the curve.
  CurvePoint pointAt(int curve, double s) const;

  /// Unit direction of segment `segment` of the curve.
  Eigen::Vector3d tangent(int curve, int segment) const;

  /// Nearest point of the curve; a hint segment (where the point was before
  /// a small move) speeds the query up.
  CurvePoint closestPoint(const Point3& p, int curve, int hintSegment = -1) const;

  /// closestPoint, but on an open line at least a thousandth of the end
  /// segment away from either end, where a fixed site sits: where a moving
  /// site may go on its line.
  CurvePoint closestInnerPoint(const Point3& p, int curve, int hintSegment = -1) const;

  /// The fixed vertices, by increasing index.
  const std::vector<int>& fixedVertices() const;
  /// Feature edges found (interior edges on feature lines).
  long long numberOfFeatureEdges() const;
  /// Feature lines (curves after the boundary loops).
  int numberOfFeatureLines() const { return size() - numberOfBoundaryLoops(); }

  /// The curve edge k (corner k to k + 1) of triangle t lies on, or -1.
  int curveOfEdge(int t, int k) const;
  /// The curves through vertex v (several at a junction), by increasing index.
  const std::vector<int>& curvesAt(int v) const;

  const SurfaceDomain& domain() const;

private:
  struct Impl;
  std::shared_ptr<const Impl> Internals; // immutable once built: copies share it
};

} // namespace cvt

#endif
