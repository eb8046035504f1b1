// Exact planar predicates on Point2 (CGAL's filtered Epick predicates) and
// the point format of the 2D domain's error messages. Internal to the
// domain's translation units: it includes CGAL.
#ifndef CVT_DOMAIN_PLANARPREDICATES_H
#define CVT_DOMAIN_PLANARPREDICATES_H

#include "Domain/PolygonDomain.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <sstream>
#include <string>

namespace cvt
{
namespace planar
{

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using KPoint = Kernel::Point_2;

inline KPoint toCgal(const Point2& p)
{
  return KPoint(p.x(), p.y());
}

/// Exact sign of the turn a -> b -> c (filtered predicate of Epick).
inline CGAL::Orientation orient(const Point2& a, const Point2& b, const Point2& c)
{
  return CGAL::orientation(toCgal(a), toCgal(b), toCgal(c));
}

/// Whether p is in the closed counter-clockwise triangle (a, b, c).
inline bool inTriangle(const Point2& a, const Point2& b, const Point2& c, const Point2& p)
{
  return orient(a, b, p) != CGAL::RIGHT_TURN && orient(b, c, p) != CGAL::RIGHT_TURN &&
    orient(c, a, p) != CGAL::RIGHT_TURN;
}

/// Whether p lies on the closed segment [a, b] (exact).
inline bool onSegment(const Point2& a, const Point2& b, const Point2& p)
{
  return orient(a, b, p) == CGAL::COLLINEAR &&
    CGAL::collinear_are_ordered_along_line(toCgal(a), toCgal(p), toCgal(b));
}

inline double cross(const Point2& u, const Point2& v)
{
  return u.x() * v.y() - u.y() * v.x();
}

/// "(x, y)" with 12 significant digits.
inline std::string formatPoint(const Point2& p)
{
  std::ostringstream out;
  out.precision(12);
  out << "(" << p.x() << ", " << p.y() << ")";
  return out.str();
}

} // namespace planar
} // namespace cvt

#endif
