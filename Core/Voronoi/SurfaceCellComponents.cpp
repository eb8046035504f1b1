// The connected components of the restricted Voronoi cells on a surface
// and the dual triangles without the strays (RestrictedVoronoiSurface.h
// says why): a part of RestrictedVoronoiSurface::Impl, in a file of its own.
#include "Voronoi/RestrictedVoronoiSurfaceImpl.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <tuple>

namespace cvt
{
using namespace surfacervd;

// The connected components of the cells (pieces of one site joined across
// the mesh edges they share), and the dual triples with the components
// that do not hold their site shared among the sites around them (see the
// header). The pieces are in face order, so each site's are too: (site,
// face) is found by bisection. The cost is linear in the pieces (one
// union-find pass), at the evaluations that ask for the dual triangles
// only; re-clipping the stray pieces costs only where there are some.
void RestrictedVoronoiSurface::Impl::separateComponents()
{
  // Pieces numbered globally, block after block: what finding the
  // components needs (the rest, below, only where there are strays).
  std::size_t count = 0;
  for (const Block& block : Blocks)
  {
    count += block.Pieces.size();
  }
  std::vector<int> site, face, blockOf, localOf;
  std::vector<unsigned char> meshEdges;
  std::vector<double> distance2;
  blockOf.reserve(count);
  localOf.reserve(count);
  site.reserve(count);
  face.reserve(count);
  meshEdges.reserve(count);
  distance2.reserve(count);
  for (std::size_t b = 0; b < Blocks.size(); ++b)
  {
    const Block& block = Blocks[b];
    for (std::size_t k = 0; k < block.Pieces.size(); ++k)
    {
      const PieceRecord& r = block.Pieces[k];
      blockOf.push_back(static_cast<int>(b));
      localOf.push_back(static_cast<int>(k));
      site.push_back(r.Site);
      face.push_back(r.Face);
      meshEdges.push_back(block.MeshEdges[k]);
      distance2.push_back(r.FaceDistance2);
    }
  }
  const int np = static_cast<int>(site.size());
  // Pieces by site (each site's in face order).
  std::vector<int> siteBegin(static_cast<std::size_t>(N) + 1, 0), bySite(static_cast<std::size_t>(np));
  for (int p = 0; p < np; ++p)
  {
    ++siteBegin[site[p] + 1];
  }
  std::partial_sum(siteBegin.begin(), siteBegin.end(), siteBegin.begin());
  {
    std::vector<int> fill(siteBegin.begin(), siteBegin.end() - 1);
    for (int p = 0; p < np; ++p)
    {
      bySite[fill[site[p]]++] = p;
    }
  }
  const auto pieceOf = [&](int i, int f) {
    const auto begin = bySite.begin() + siteBegin[i], end = bySite.begin() + siteBegin[i + 1];
    const auto it = std::lower_bound(begin, end, f, [&](int p, int value) { return face[p] < value; });
    return it != end && face[*it] == f ? *it : -1;
  };
  // Union-find over the pieces; a root is its component's first piece.
  std::vector<int> parent(static_cast<std::size_t>(np));
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int p) {
    while (parent[p] != p)
    {
      parent[p] = parent[parent[p]];
      p = parent[p];
    }
    return p;
  };
  const std::vector<std::array<int, 3>>& adjacency = Domain.adjacency();
  for (int p = 0; p < np; ++p)
  {
    for (int k = 0; k < 3; ++k)
    {
      // A piece with an edge on mesh edge k holds the cell's segment of it,
      // which the same cell's piece across it (if any) holds too.
      const int across = (meshEdges[p] >> k) & 1 ? adjacency[face[p]][k] : -1;
      const int q = across >= 0 ? pieceOf(site[p], across) : -1;
      if (q >= 0)
      {
        const int a = find(p), b = find(q);
        parent[std::max(a, b)] = std::min(a, b);
      }
    }
  }
  // The site's own component: the one of its piece nearest to it (on the
  // face it lies on, for a site on the surface), as siteFaces().
  std::vector<int> own(static_cast<std::size_t>(N), -1);
  long long strayPieces = 0;
  for (Eigen::Index i = 0; i < N; ++i)
  {
    int nearest = -1;
    for (int e = siteBegin[i]; e < siteBegin[i + 1]; ++e)
    {
      const int p = bySite[e];
      nearest = nearest < 0 || distance2[p] < distance2[nearest] ? p : nearest;
    }
    if (nearest < 0)
    {
      continue;
    }
    own[i] = find(nearest);
    bool several = false;
    for (int e = siteBegin[i]; e < siteBegin[i + 1]; ++e)
    {
      const bool stray = find(bySite[e]) != own[i];
      several = several || stray;
      strayPieces += stray;
    }
    Stats.SitesWithSeveralComponents += several;
  }
  if (strayPieces == 0)
  {
    return; // the usual case: every cell one component, the triples stand
  }
  // The rest of a piece's data, read where the blocks hold it: its record,
  // and its edges (label, length) with their first vertices.
  const auto record = [&](int p) -> const PieceRecord& { return Blocks[blockOf[p]].Pieces[localOf[p]]; };
  const auto edgesOf = [&](int p) {
    const Block& block = Blocks[blockOf[p]];
    const std::size_t k = static_cast<std::size_t>(localOf[p]);
    const int begin = block.BorderBegin[k];
    const int end = k + 1 < block.BorderBegin.size() ? block.BorderBegin[k + 1] : static_cast<int>(block.Borders.size());
    return std::make_tuple(block.Borders.data() + begin, block.Borders.data() + end, block.Outline.data() + begin);
  };
  // The stray components, in the order of their first piece.
  std::vector<int> componentOf(static_cast<std::size_t>(np), -1);
  std::vector<std::vector<int>> components;
  for (int p = 0; p < np; ++p)
  {
    const int root = find(p);
    if (root == own[site[p]])
    {
      continue;
    }
    if (componentOf[root] < 0)
    {
      componentOf[root] = static_cast<int>(components.size());
      components.emplace_back();
    }
    components[componentOf[root]].push_back(p);
  }
  // A stray region: stray pieces joined across the bisector edges between
  // them and across the mesh edges (their components). Its site x taken
  // out, the region belongs to the sites whose own pieces border it: each
  // point to the nearest of them. Points on the region's border with such
  // a site b are equidistant to x and b and nearer to them than to any
  // other site, so b's part of the region continues b's own piece, and the
  // region's corners (x, b, c) vanish (b and c meet along their bisector
  // into the region); the new RVD vertices are the corners of the parts
  // inside the pieces. This is the diagram of the sheet's own sites, the
  // other sheet's left out: no triangle joins the two.
  std::vector<char> stray(static_cast<std::size_t>(np), 0);
  for (const std::vector<int>& component : components)
  {
    for (int p : component)
    {
      stray[p] = 1;
    }
  }
  std::vector<int> region(static_cast<std::size_t>(np));
  std::iota(region.begin(), region.end(), 0);
  const auto findRegion = [&](int p) {
    while (region[p] != p)
    {
      region[p] = region[region[p]];
      p = region[p];
    }
    return p;
  };
  for (int p = 0; p < np; ++p)
  {
    if (stray[p])
    {
      const int a = findRegion(p), b = findRegion(find(p));
      region[std::max(a, b)] = std::min(a, b);
    }
  }
  std::vector<int> regionOf(static_cast<std::size_t>(np), -1);
  std::vector<std::vector<int>> regions;      // their pieces
  std::vector<std::vector<int>> regionSites;  // the own sites bordering them
  for (int p = 0; p < np; ++p)
  {
    if (!stray[p])
    {
      continue;
    }
    const auto [begin, end, points] = edgesOf(p);
    for (const std::pair<int, double>* e = begin; e != end; ++e)
    {
      const int q = e->first >= 0 ? pieceOf(e->first, face[p]) : -1;
      if (q >= 0 && stray[q])
      {
        const int a = findRegion(p), b = findRegion(q);
        region[std::max(a, b)] = std::min(a, b);
      }
    }
  }
  for (int p = 0; p < np; ++p)
  {
    if (!stray[p])
    {
      continue;
    }
    const int root = findRegion(p);
    if (regionOf[root] < 0)
    {
      regionOf[root] = static_cast<int>(regions.size());
      regions.emplace_back();
      regionSites.emplace_back();
    }
    const int r = regionOf[root];
    regions[r].push_back(p);
    const auto [begin, end, points] = edgesOf(p);
    for (const std::pair<int, double>* e = begin; e != end; ++e)
    {
      const int q = e->first >= 0 ? pieceOf(e->first, face[p]) : -1;
      if (q >= 0 && !stray[q])
      {
        regionSites[r].push_back(site[q]);
      }
    }
  }
  // The parts: each piece of a region clipped, for each bordering site b
  // near it, by the bisectors of b with the others near it (a site farther
  // from the piece's centroid than the nearest one plus twice the piece's
  // diameter is nearer to no point of it). Labels: the edges of the piece
  // get none (kept; no vertex on them is a new one), a bisector edge its
  // site.
  constexpr int Inherited = std::numeric_limits<int>::min();
  Polygon current, next;
  std::vector<double> sides;
  std::vector<int> near;
  std::vector<std::pair<double, int>> byDistance;
  std::vector<std::array<int, 3>> fresh;
  std::vector<std::vector<std::pair<int, double>>> componentShares(components.size());
  for (std::size_t r = 0; r < regions.size(); ++r)
  {
    std::vector<int>& candidates = regionSites[r];
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    for (int p : regions[r])
    {
      const auto [begin, end, polygon] = edgesOf(p);
      const int corners = static_cast<int>(end - begin);
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      for (int k = 0; k < corners; ++k)
      {
        centre += polygon[k];
      }
      centre /= static_cast<double>(corners);
      double diameter2 = 0.0, nearest2 = std::numeric_limits<double>::infinity();
      for (int k = 0; k < corners; ++k)
      {
        diameter2 = std::max(diameter2, (polygon[k] - centre).squaredNorm());
      }
      for (int b : candidates)
      {
        nearest2 = std::min(nearest2, (X[b] - centre).squaredNorm());
      }
      const double reach = std::sqrt(nearest2) + 4.0 * std::sqrt(diameter2);
      near.clear();
      for (int b : candidates)
      {
        if ((X[b] - centre).squaredNorm() <= reach * reach)
        {
          near.push_back(b);
        }
      }
      const Eigen::Vector3d& normal = Normals[face[p]];
      for (int b : near)
      {
        const Eigen::Vector3d& xb = X[b];
        current.prepare(static_cast<std::size_t>(corners));
        for (int k = 0; k < corners; ++k)
        {
          current.push(polygon[k] - xb, Inherited);
        }
        // The others by distance from b: none beyond twice the part's
        // radius around b can cut (the security radius, as in clipCell).
        double radius2 = 0.0;
        for (const PolygonVertex& v : current)
        {
          radius2 = std::max(radius2, v.Norm2);
        }
        byDistance.clear();
        for (int z : near)
        {
          if (z != b)
          {
            byDistance.emplace_back((X[z] - xb).squaredNorm(), z);
          }
        }
        std::sort(byDistance.begin(), byDistance.end());
        for (const auto& [d2, z] : byDistance)
        {
          if (current.empty() || d2 > 4.0 * radius2)
          {
            break;
          }
          const Eigen::Vector3d n = X[z] - xb;
          if (clipByBisector(current, next, sides, n, 0.5 * d2, z, radius2))
          {
            current.swap(next);
          }
        }
        if (current.empty())
        {
          continue;
        }
        double partArea = 0.0;
        const std::size_t m = current.size();
        for (std::size_t k = 1; k + 1 < m; ++k)
        {
          partArea += 0.5 * normal.dot((current[k].P - current[0].P).cross(current[k + 1].P - current[0].P));
        }
        auto& share = componentShares[componentOf[find(p)]];
        auto it = std::find_if(share.begin(), share.end(), [&](const auto& s) { return s.first == b; });
        if (it == share.end())
        {
          share.emplace_back(b, 0.0);
          it = share.end() - 1;
        }
        it->second += partArea;
        for (std::size_t k = 0; k < m; ++k)
        {
          const int in = current[k == 0 ? m - 1 : k - 1].Label;
          const int out = current[k].Label;
          if (in >= 0 && out >= 0 && in != out)
          {
            fresh.push_back({ Order[b], Order[in], Order[out] });
          }
        }
      }
    }
  }
  for (std::size_t c = 0; c < components.size(); ++c)
  {
    StrayComponent component;
    component.Site = Order[site[components[c].front()]];
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    for (int p : components[c])
    {
      component.Area += record(p).Area;
      component.Mass += record(p).Moments.Mass;
      m += record(p).Moments.Moment;
    }
    const auto& share = componentShares[c];
    if (!share.empty())
    {
      component.Owner = Order[std::max_element(share.begin(), share.end(), [](const auto& a, const auto& b) {
        return a.second < b.second || (a.second == b.second && a.first > b.first);
      })->first];
    }
    component.Centroid = component.Mass > 0.0 ? Point3(m / component.Mass) : Point3(X[site[components[c].front()]]);
    Strays.push_back(component);
  }
  Stats.StrayComponents = static_cast<long long>(components.size());
  // The triples: those of RVD vertices where no stray piece meets, and the
  // new ones (a sliver's piece, dropped, counts as its site's own).
  const auto strayAt = [&](int i, int f) {
    const int p = pieceOf(i, f);
    return p >= 0 && stray[p];
  };
  Duals.clear();
  for (const Block& block : Blocks)
  {
    for (std::size_t k = 0; k < block.Corners.size(); ++k)
    {
      const DualCorner& corner = block.Corners[k];
      if (!strayAt(corner.Site, corner.Face) && !strayAt(corner.In, corner.Face) && !strayAt(corner.Out, corner.Face))
      {
        Duals.push_back(block.Duals[k]);
      }
    }
  }
  for (std::array<int, 3> t : fresh)
  {
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    Duals.push_back(t);
  }
}

} // namespace cvt
