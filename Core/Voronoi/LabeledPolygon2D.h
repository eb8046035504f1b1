// A convex polygon whose edges remember where they came from, and its
// clipping by a half-plane (Sutherland–Hodgman).
//
// Voronoi cells start with edges labelled by the neighbouring site (the
// bisector they lie on); clipping by a domain edge introduces edges labelled
// by that edge. The labels are what later identify the Voronoi facets (for
// the Hessian) and the seams between convex parts of the domain (for merging
// output pieces).
#ifndef CVT_VORONOI_LABELEDPOLYGON2D_H
#define CVT_VORONOI_LABELEDPOLYGON2D_H

#include <Eigen/Core>

#include <vector>

namespace cvt
{

/// Edge labels: >= 0 a neighbouring site (bisector edge).
namespace EdgeLabel
{
constexpr int DomainBoundary = -1;
constexpr int Frame = -2; ///< bisector with a far frame vertex
/// An interior diagonal of the domain partition, id d >= 0.
constexpr int diagonal(int d) { return -3 - d; }
constexpr bool isDiagonal(int label) { return label <= -3; }
constexpr int diagonalId(int label) { return -3 - label; }
} // namespace EdgeLabel

struct LabeledPolygon2D
{
  std::vector<Eigen::Vector2d> Vertices;
  std::vector<int> Labels; ///< Labels[k] labels the edge Vertices[k] -> Vertices[k+1]

  std::size_t size() const { return Vertices.size(); }
  void clear()
  {
    Vertices.clear();
    Labels.clear();
  }
  void push(const Eigen::Vector2d& v, int label)
  {
    Vertices.push_back(v);
    Labels.push_back(label);
  }
};

/// Keeps the part of `polygon` left of the directed line a -> b (points on
/// the line count as inside); new edges along the line get `label`.
/// Returns false, leaving `polygon` untouched, when it lies entirely inside.
/// `scratch` is reused storage.
inline bool clipByHalfPlane(LabeledPolygon2D& polygon, const Eigen::Vector2d& a,
  const Eigen::Vector2d& b, int label, LabeledPolygon2D& scratch, std::vector<double>& side)
{
  const std::size_t m = polygon.size();
  const Eigen::Vector2d e = b - a;
  side.resize(m);
  bool allInside = true, allOutside = true;
  for (std::size_t k = 0; k < m; ++k)
  {
    const Eigen::Vector2d& v = polygon.Vertices[k];
    side[k] = e.x() * (v.y() - a.y()) - e.y() * (v.x() - a.x());
    allInside = allInside && side[k] >= 0.0;
    allOutside = allOutside && side[k] < 0.0;
  }
  if (allInside)
  {
    return false;
  }
  if (allOutside)
  {
    polygon.clear();
    return true;
  }
  scratch.clear();
  for (std::size_t k = 0; k < m; ++k)
  {
    const std::size_t next = (k + 1 == m) ? 0 : k + 1;
    const Eigen::Vector2d& p = polygon.Vertices[k];
    const Eigen::Vector2d& q = polygon.Vertices[next];
    const double sp = side[k], sq = side[next];
    const int edgeLabel = polygon.Labels[k];
    if (sp >= 0.0)
    {
      scratch.push(p, edgeLabel);
      if (sq < 0.0)
      {
        const double t = sp / (sp - sq);
        scratch.push(p + t * (q - p), label);
      }
    }
    else if (sq >= 0.0)
    {
      const double t = sp / (sp - sq);
      scratch.push(p + t * (q - p), edgeLabel);
    }
  }
  std::swap(polygon, scratch);
  return true;
}

} // namespace cvt

#endif
