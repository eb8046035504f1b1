// Reading polygon loops: the clean-up of one loop (spikes, repeated
// points) and the validation and constrained Delaunay triangulation
// (CGAL, exact predicates, no Steiner points) of a set of loops, which
// PolygonDomain builds on. Errors name the loop and vertex.
#ifndef CVT_DOMAIN_LOOPTRIANGULATION_H
#define CVT_DOMAIN_LOOPTRIANGULATION_H

#include "Domain/PolygonDomain.h"

#include <array>
#include <functional>
#include <string>
#include <vector>

namespace cvt
{

/// Loops as index lists into a point array, with the words used to name
/// their vertices in error messages.
struct IndexedLoops
{
  const std::vector<Point2>* Points = nullptr;
  std::vector<std::vector<int>> Loops;
  std::function<std::string(int loop)> NameLoop;
  std::function<std::string(int loop, int position)> NameVertex;
};

struct LoopTriangulation
{
  std::vector<bool> CounterClockwise;         ///< orientation of each loop as given
  std::vector<bool> Hole;                     ///< inside an odd number of other loops
  std::vector<bool> DomainOnLeft;             ///< the domain lies left of the loop as given
  std::vector<std::array<int, 3>> Triangles; ///< counter-clockwise, odd nesting depth
};

/// Removes the spikes of a loop (positions `kept` into `loop`, cyclic, no
/// two consecutive equal): a vertex q whose edges p -> q -> r run back along
/// each other (collinear, r on the side of p; r = p included) is the tip of
/// a zero-width spike, and p -> r bounds the same region of odd winding
/// depth. Rounded coordinates make many (Natural Earth at 1:10m in
/// world-atlas: an island's coast going out and back along one edge).
void removeSpikes(const PolygonLoop& loop, std::vector<int>& kept);

/// A loop that passes one point twice, split there into two loops, until
/// no piece repeats a point; pieces of two vertices are dropped. This
/// undoes the "keyhole" encoding of a polygon with holes as one loop (the
/// outer boundary, a bridge edge to the hole, the hole, the bridge back),
/// which OBJ and GIS exports use: the bridge has no area, so the region is
/// unchanged (pieces cut off by a split with all their vertices on one line
/// are dropped too). `kept` indexes `loop` (no consecutive duplicates); the
/// pieces index it too. A loop that touches itself at a point (a figure
/// eight) is split as well, and the validation then reports its two pieces
/// touching.
std::vector<std::vector<int>> splitAtRepeatedPoints(const PolygonLoop& loop, const std::vector<int>& kept);

/// Validates the loops (each simple, pairwise disjoint, positive area) and
/// triangulates the region of odd nesting depth. Throws InvalidDomainError,
/// also should CGAL ever fail a precondition (a safety net: the checks
/// above it are meant to exclude that).
LoopTriangulation triangulateLoops(const IndexedLoops& in);

} // namespace cvt

#endif
