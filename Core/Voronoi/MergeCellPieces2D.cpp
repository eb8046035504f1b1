#include "Voronoi/MergeCellPieces2D.h"

namespace cvt
{

namespace
{
bool near(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double tolerance)
{
  return (a - b).lpNorm<Eigen::Infinity>() <= tolerance;
}

// A followed by B glued along A's edge k and B's edge l (reverse of each other).
LabeledPolygon2D glue(const LabeledPolygon2D& a, std::size_t k, const LabeledPolygon2D& b,
  std::size_t l)
{
  const std::size_t m = a.size(), n = b.size();
  LabeledPolygon2D out;
  for (std::size_t t = 1; t <= m; ++t) // a[k+1], ..., a[k]
  {
    const std::size_t idx = (k + t) % m;
    out.push(a.Vertices[idx], a.Labels[idx]);
  }
  out.Labels.back() = b.Labels[(l + 1) % n]; // a[k] now continues along b
  for (std::size_t t = 2; t < n; ++t)        // b[l+2], ..., b[l-1]
  {
    const std::size_t idx = (l + t) % n;
    out.push(b.Vertices[idx], b.Labels[idx]);
  }
  return out;
}

// Drops zero-length edges and vertices in the middle of one bisector edge.
void simplify(LabeledPolygon2D& polygon)
{
  bool changed = true;
  while (changed && polygon.size() > 3)
  {
    changed = false;
    const std::size_t m = polygon.size();
    for (std::size_t k = 0; k < m; ++k)
    {
      const std::size_t prev = (k + m - 1) % m, next = (k + 1) % m;
      const bool duplicate = polygon.Vertices[k] == polygon.Vertices[next];
      const bool straight = polygon.Labels[prev] >= 0 && polygon.Labels[prev] == polygon.Labels[k];
      if (duplicate || straight)
      {
        // Removing vertex k: the edge prev -> next keeps prev's label.
        polygon.Vertices.erase(polygon.Vertices.begin() + k);
        polygon.Labels.erase(polygon.Labels.begin() + k);
        changed = true;
        break;
      }
    }
  }
}
} // namespace

void mergeCellPieces(std::vector<CellPiece2D>& pieces, double tolerance)
{
  bool merged = true;
  while (merged)
  {
    merged = false;
    for (std::size_t a = 0; a < pieces.size() && !merged; ++a)
    {
      const LabeledPolygon2D& pa = pieces[a].Polygon;
      for (std::size_t k = 0; k < pa.size() && !merged; ++k)
      {
        if (!EdgeLabel::isDiagonal(pa.Labels[k]))
        {
          continue;
        }
        const Eigen::Vector2d& a0 = pa.Vertices[k];
        const Eigen::Vector2d& a1 = pa.Vertices[(k + 1) % pa.size()];
        for (std::size_t b = 0; b < pieces.size() && !merged; ++b)
        {
          const LabeledPolygon2D& pb = pieces[b].Polygon;
          if (b == a)
          {
            continue;
          }
          for (std::size_t l = 0; l < pb.size(); ++l)
          {
            if (pb.Labels[l] == pa.Labels[k] && near(pb.Vertices[l], a1, tolerance) &&
              near(pb.Vertices[(l + 1) % pb.size()], a0, tolerance))
            {
              pieces[a].Polygon = glue(pa, k, pb, l);
              pieces[a].Moments += pieces[b].Moments;
              pieces.erase(pieces.begin() + b);
              merged = true;
              break;
            }
          }
        }
      }
    }
  }
  for (CellPiece2D& piece : pieces)
  {
    simplify(piece.Polygon);
  }
}

} // namespace cvt
