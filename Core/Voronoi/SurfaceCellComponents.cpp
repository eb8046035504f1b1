// The connected components of the restricted Voronoi cells on a surface
// and the dual triangles without the strays (RestrictedVoronoiSurface.h
// says why): a part of RestrictedVoronoiSurface::Impl, in a file of its own.
#include "Voronoi/RestrictedVoronoiSurfaceImpl.h"

#include "Common/DisjointSets.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

namespace cvt
{
using namespace surfacervd;

namespace
{
// The pieces of all blocks numbered globally, block after block. What
// finding the components reads of every piece is copied into arrays of its
// own; the rest is read where the blocks hold it, for the strays only.
// The blocks are in face order, so each site's pieces are too: the piece
// of (site, face) is found by bisection.
struct NumberedPieces
{
  // A piece's edges (label as PolygonVertex's, length), and parallel to
  // them their first vertices: the piece's polygon.
  struct Edges
  {
    const std::pair<int, double>* Begin;
    const std::pair<int, double>* End;
    const Point3* Points;
  };

  NumberedPieces(const std::vector<Block>& blocks, Eigen::Index sites)
    : Blocks(blocks)
  {
    std::size_t count = 0;
    for (const Block& block : Blocks)
    {
      count += block.Pieces.size();
    }
    BlockOf.reserve(count);
    LocalOf.reserve(count);
    Site.reserve(count);
    Face.reserve(count);
    MeshEdges.reserve(count);
    Distance2.reserve(count);
    for (std::size_t b = 0; b < Blocks.size(); ++b)
    {
      const Block& block = Blocks[b];
      for (std::size_t k = 0; k < block.Pieces.size(); ++k)
      {
        const PieceRecord& r = block.Pieces[k];
        BlockOf.push_back(static_cast<int>(b));
        LocalOf.push_back(static_cast<int>(k));
        Site.push_back(r.Site);
        Face.push_back(r.Face);
        MeshEdges.push_back(block.MeshEdges[k]);
        Distance2.push_back(r.FaceDistance2);
      }
    }
    const int np = size();
    SiteBegin.assign(static_cast<std::size_t>(sites) + 1, 0);
    BySite.resize(static_cast<std::size_t>(np));
    for (int p = 0; p < np; ++p)
    {
      ++SiteBegin[Site[p] + 1];
    }
    std::partial_sum(SiteBegin.begin(), SiteBegin.end(), SiteBegin.begin());
    std::vector<int> fill(SiteBegin.begin(), SiteBegin.end() - 1);
    for (int p = 0; p < np; ++p)
    {
      BySite[fill[Site[p]]++] = p;
    }
  }

  int size() const { return static_cast<int>(Site.size()); }

  // The piece of site i on face f, or -1.
  int pieceOf(int i, int f) const
  {
    const auto begin = BySite.begin() + SiteBegin[i], end = BySite.begin() + SiteBegin[i + 1];
    const auto it = std::lower_bound(begin, end, f, [&](int p, int value) { return Face[p] < value; });
    return it != end && Face[*it] == f ? *it : -1;
  }

  const PieceRecord& record(int p) const { return Blocks[BlockOf[p]].Pieces[LocalOf[p]]; }

  Edges edgesOf(int p) const
  {
    const Block& block = Blocks[BlockOf[p]];
    const std::size_t k = static_cast<std::size_t>(LocalOf[p]);
    const int begin = block.BorderBegin[k];
    const int end = k + 1 < block.BorderBegin.size() ? block.BorderBegin[k + 1] : static_cast<int>(block.Borders.size());
    return { block.Borders.data() + begin, block.Borders.data() + end, block.Outline.data() + begin };
  }

  const std::vector<Block>& Blocks;
  std::vector<int> Site, Face, BlockOf, LocalOf;
  std::vector<unsigned char> MeshEdges; // bit k: the piece has an edge on mesh edge k
  std::vector<double> Distance2;        // squared distance from its site to its face
  // Site i's pieces, in face order: BySite[SiteBegin[i]] up to BySite[SiteBegin[i + 1]].
  std::vector<int> SiteBegin, BySite;
};

// The connected components of the cells: a piece with an edge on a mesh
// edge holds the cell's segment of it, which the same cell's piece across
// it (if any) holds too, so the two are one component.
DisjointSets connectAcrossMeshEdges(const NumberedPieces& pieces, const std::vector<std::array<int, 3>>& adjacency)
{
  DisjointSets components(static_cast<std::size_t>(pieces.size()));
  for (int p = 0; p < pieces.size(); ++p)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int across = (pieces.MeshEdges[p] >> k) & 1 ? adjacency[pieces.Face[p]][k] : -1;
      const int q = across >= 0 ? pieces.pieceOf(pieces.Site[p], across) : -1;
      if (q >= 0)
      {
        components.unite(p, q);
      }
    }
  }
  return components;
}

// Each site's own component: the one of its piece nearest to it (on the
// face it lies on, for a site on the surface: the component holding it),
// the piece siteFaces() names. Root[i] is its root, -1 for an empty cell. The counts say whether there is anything to
// separate: in the usual case every cell is one component.
struct OwnComponents
{
  std::vector<int> Root;
  long long StrayPieces = 0;      // pieces outside their site's own component
  long long SitesWithSeveral = 0; // sites that have some
};

OwnComponents findOwnComponents(const NumberedPieces& pieces, DisjointSets& components, Eigen::Index sites)
{
  OwnComponents own;
  own.Root.assign(static_cast<std::size_t>(sites), -1);
  for (Eigen::Index i = 0; i < sites; ++i)
  {
    int nearest = -1;
    for (int e = pieces.SiteBegin[i]; e < pieces.SiteBegin[i + 1]; ++e)
    {
      const int p = pieces.BySite[e];
      nearest = nearest < 0 || pieces.Distance2[p] < pieces.Distance2[nearest] ? p : nearest;
    }
    if (nearest < 0)
    {
      continue;
    }
    own.Root[i] = components.find(nearest);
    bool several = false;
    for (int e = pieces.SiteBegin[i]; e < pieces.SiteBegin[i + 1]; ++e)
    {
      const bool stray = components.find(pieces.BySite[e]) != own.Root[i];
      several = several || stray;
      own.StrayPieces += stray;
    }
    own.SitesWithSeveral += several;
  }
  return own;
}

// The stray components (those not holding their site), in the order of
// their first piece, which is the order they are reported in.
struct StrayComponents
{
  std::vector<int> ComponentOf;         // per piece: its stray component, -1 for an own one's
  std::vector<std::vector<int>> Pieces; // per stray component: its pieces, in order

  bool isStray(int p) const { return ComponentOf[p] >= 0; }
};

StrayComponents collectStrays(const NumberedPieces& pieces, DisjointSets& components, const OwnComponents& own)
{
  StrayComponents strays;
  strays.ComponentOf.assign(static_cast<std::size_t>(pieces.size()), -1);
  std::vector<int> ofRoot(static_cast<std::size_t>(pieces.size()), -1);
  for (int p = 0; p < pieces.size(); ++p)
  {
    const int root = components.find(p);
    if (root == own.Root[pieces.Site[p]])
    {
      continue;
    }
    if (ofRoot[root] < 0)
    {
      ofRoot[root] = static_cast<int>(strays.Pieces.size());
      strays.Pieces.emplace_back();
    }
    strays.ComponentOf[p] = ofRoot[root];
    strays.Pieces[ofRoot[root]].push_back(p);
  }
  return strays;
}

// A stray region: stray pieces joined across the bisector edges between
// them and across the mesh edges (their components). Strays of different
// sites that touch are shared out together: the sites they go to are
// those around the whole region, whose own pieces border it (Sites:
// sorted, once each), not each other.
struct StrayRegion
{
  std::vector<int> Pieces;
  std::vector<int> Sites;
};

std::vector<StrayRegion> findStrayRegions(
  const NumberedPieces& pieces, DisjointSets& components, const StrayComponents& strays)
{
  const int np = pieces.size();
  DisjointSets joined(static_cast<std::size_t>(np));
  for (int p = 0; p < np; ++p)
  {
    if (strays.isStray(p))
    {
      joined.unite(p, components.find(p));
    }
  }
  for (int p = 0; p < np; ++p)
  {
    if (!strays.isStray(p))
    {
      continue;
    }
    const auto [begin, end, points] = pieces.edgesOf(p);
    for (const std::pair<int, double>* e = begin; e != end; ++e)
    {
      const int q = e->first >= 0 ? pieces.pieceOf(e->first, pieces.Face[p]) : -1;
      if (q >= 0 && strays.isStray(q))
      {
        joined.unite(p, q);
      }
    }
  }
  // The regions numbered in the order of their first piece, not by root.
  std::vector<int> regionOf(static_cast<std::size_t>(np), -1);
  std::vector<StrayRegion> regions;
  for (int p = 0; p < np; ++p)
  {
    if (!strays.isStray(p))
    {
      continue;
    }
    const int root = joined.find(p);
    if (regionOf[root] < 0)
    {
      regionOf[root] = static_cast<int>(regions.size());
      regions.emplace_back();
    }
    StrayRegion& region = regions[regionOf[root]];
    region.Pieces.push_back(p);
    const auto [begin, end, points] = pieces.edgesOf(p);
    for (const std::pair<int, double>* e = begin; e != end; ++e)
    {
      const int q = e->first >= 0 ? pieces.pieceOf(e->first, pieces.Face[p]) : -1;
      if (q >= 0 && !strays.isStray(q))
      {
        region.Sites.push_back(pieces.Site[q]);
      }
    }
  }
  for (StrayRegion& region : regions)
  {
    std::sort(region.Sites.begin(), region.Sites.end());
    region.Sites.erase(std::unique(region.Sites.begin(), region.Sites.end()), region.Sites.end());
  }
  return regions;
}

// The sites among `candidates` that may be nearest to some point of a
// piece (its polygon's `corners` points): a site farther from the piece's
// centroid than the nearest one plus twice the piece's diameter is nearer
// to no point of it, and need not clip it.
void sitesNearPiece(const Point3* polygon, int corners, const std::vector<int>& candidates,
  const std::vector<Eigen::Vector3d>& X, std::vector<int>& near)
{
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
}

// Site b's part of a stray piece: the piece clipped by the bisectors of b
// with the other sites near it, in coordinates relative to x_b. Labels:
// the piece's own edges get Inherited (kept; no vertex on them is a new
// one), a bisector edge its site. The storage is reused from part to part.
class PartClipper
{
public:
  static constexpr int Inherited = std::numeric_limits<int>::min();

  const Polygon& clip(const Point3* polygon, int corners, int b, const std::vector<int>& near,
    const std::vector<Eigen::Vector3d>& X)
  {
    const Eigen::Vector3d& xb = X[b];
    Current.prepare(static_cast<std::size_t>(corners));
    for (int k = 0; k < corners; ++k)
    {
      Current.push(polygon[k] - xb, Inherited);
    }
    // The others by distance from b: none beyond twice the part's radius
    // around b can cut (the security radius, as in clipCell).
    double radius2 = 0.0;
    for (const PolygonVertex& v : Current)
    {
      radius2 = std::max(radius2, v.Norm2);
    }
    ByDistance.clear();
    for (int z : near)
    {
      if (z != b)
      {
        ByDistance.emplace_back((X[z] - xb).squaredNorm(), z);
      }
    }
    std::sort(ByDistance.begin(), ByDistance.end());
    for (const auto& [d2, z] : ByDistance)
    {
      if (Current.empty() || d2 > 4.0 * radius2)
      {
        break;
      }
      const Eigen::Vector3d n = X[z] - xb;
      if (clipByBisector(Current, Next, Sides, n, 0.5 * d2, z, radius2))
      {
        Current.swap(Next);
      }
    }
    return Current;
  }

private:
  Polygon Current, Next;
  std::vector<double> Sides;
  std::vector<std::pair<double, int>> ByDistance;
};

// The area of a convex polygon in the plane of `normal` (a fan from its
// first vertex).
double polygonArea(const Polygon& polygon, const Eigen::Vector3d& normal)
{
  double area = 0.0;
  const std::size_t m = polygon.size();
  for (std::size_t k = 1; k + 1 < m; ++k)
  {
    area += 0.5 * normal.dot((polygon[k].P - polygon[0].P).cross(polygon[k + 1].P - polygon[0].P));
  }
  return area;
}

// The triples (b, in, out) of the corners of site b's part where two
// bisector edges meet, in the caller's numbers: the new RVD vertices (no
// vertex on the piece's own edges is a new one).
void appendNewCorners(
  const Polygon& part, int b, const std::vector<int>& order, std::vector<std::array<int, 3>>& triples)
{
  const std::size_t m = part.size();
  for (std::size_t k = 0; k < m; ++k)
  {
    const int in = part[k == 0 ? m - 1 : k - 1].Label;
    const int out = part[k].Label;
    if (in >= 0 && out >= 0 && in != out)
    {
      triples.push_back({ order[b], order[in], order[out] });
    }
  }
}

// What sharing the stray regions produced: per stray component, the area
// each site got of it (site, area), in the order the sites first got
// some; and the triples of the new RVD vertices, in the caller's numbers.
struct StraySharing
{
  std::vector<std::vector<std::pair<int, double>>> Shares;
  std::vector<std::array<int, 3>> Triples;
};

// Shares the stray regions out. Its site x taken out, a region belongs to
// the sites whose own pieces border it: each point to the nearest of them.
// Points on the region's border with such a site b are equidistant to x
// and b and nearer to them than to any other site, so b's part of the
// region continues b's own piece, and the region's corners (x, b, c)
// vanish (b and c meet along their bisector into the region); the new RVD
// vertices are the corners of the parts inside the pieces, where two
// bisector edges meet. This is the diagram of the sheet's own sites, the
// other sheet's left out: no triangle joins the two.
StraySharing shareStrayRegions(const NumberedPieces& pieces, const StrayComponents& strays,
  const std::vector<StrayRegion>& regions, const std::vector<Eigen::Vector3d>& X,
  const std::vector<Eigen::Vector3d>& normals, const std::vector<int>& order)
{
  StraySharing sharing;
  sharing.Shares.resize(strays.Pieces.size());
  PartClipper clipper;
  std::vector<int> near;
  for (const StrayRegion& region : regions)
  {
    for (int p : region.Pieces)
    {
      const auto [begin, end, polygon] = pieces.edgesOf(p);
      const int corners = static_cast<int>(end - begin);
      sitesNearPiece(polygon, corners, region.Sites, X, near);
      const Eigen::Vector3d& normal = normals[pieces.Face[p]];
      std::vector<std::pair<int, double>>& share = sharing.Shares[strays.ComponentOf[p]];
      for (int b : near)
      {
        const Polygon& part = clipper.clip(polygon, corners, b, near, X);
        if (part.empty())
        {
          continue;
        }
        auto it = std::find_if(share.begin(), share.end(), [&](const auto& s) { return s.first == b; });
        if (it == share.end())
        {
          share.emplace_back(b, 0.0);
          it = share.end() - 1;
        }
        it->second += polygonArea(part, normal);
        appendNewCorners(part, b, order, sharing.Triples);
      }
    }
  }
  return sharing;
}

// The stray components as reported, in the caller's numbers: area, mass
// and centroid of rho on each, and its owner, the site that got most of
// its area (of equal areas, the smaller inside number's), -1 if none got
// any (its triples were dropped).
std::vector<RestrictedVoronoiSurface::StrayComponent> describeStrays(const NumberedPieces& pieces,
  const StrayComponents& strays, const StraySharing& sharing, const std::vector<Eigen::Vector3d>& X,
  const std::vector<int>& order)
{
  std::vector<RestrictedVoronoiSurface::StrayComponent> described;
  for (std::size_t c = 0; c < strays.Pieces.size(); ++c)
  {
    RestrictedVoronoiSurface::StrayComponent component;
    const int site = pieces.Site[strays.Pieces[c].front()];
    component.Site = order[site];
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    for (int p : strays.Pieces[c])
    {
      component.Area += pieces.record(p).Area;
      component.Mass += pieces.record(p).Moments.Mass;
      m += pieces.record(p).Moments.Moment;
    }
    const auto& share = sharing.Shares[c];
    if (!share.empty())
    {
      component.Owner = order[std::max_element(share.begin(), share.end(), [](const auto& a, const auto& b) {
        return a.second < b.second || (a.second == b.second && a.first > b.first);
      })->first];
    }
    component.Centroid = component.Mass > 0.0 ? Point3(m / component.Mass) : Point3(X[site]);
    described.push_back(component);
  }
  return described;
}

// The dual triples: those of the RVD vertices where no stray piece meets,
// and the new ones, each rotated to start at its smallest index. A
// sliver's piece, dropped, counts as its site's own.
std::vector<std::array<int, 3>> dualsWithoutStrays(const std::vector<Block>& blocks,
  const NumberedPieces& pieces, const StrayComponents& strays, const StraySharing& sharing)
{
  const auto strayAt = [&](int i, int f) {
    const int p = pieces.pieceOf(i, f);
    return p >= 0 && strays.isStray(p);
  };
  std::vector<std::array<int, 3>> duals;
  for (const Block& block : blocks)
  {
    for (std::size_t k = 0; k < block.Corners.size(); ++k)
    {
      const DualCorner& corner = block.Corners[k];
      if (!strayAt(corner.Site, corner.Face) && !strayAt(corner.In, corner.Face) && !strayAt(corner.Out, corner.Face))
      {
        duals.push_back(block.Duals[k]);
      }
    }
  }
  for (std::array<int, 3> t : sharing.Triples)
  {
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    duals.push_back(t);
  }
  return duals;
}
} // namespace

// The connected components of the cells (pieces of one site joined across
// the mesh edges they share), and the dual triples with the components
// that do not hold their site shared among the sites around them (see the
// header). The cost is linear in the pieces (one union-find pass), at the
// evaluations that ask for the dual triangles only; re-clipping the stray
// pieces costs only where there are some.
void RestrictedVoronoiSurface::Impl::separateComponents()
{
  const NumberedPieces pieces(Blocks, N);
  DisjointSets components = connectAcrossMeshEdges(pieces, Domain.adjacency());
  const OwnComponents own = findOwnComponents(pieces, components, N);
  Stats.SitesWithSeveralComponents += own.SitesWithSeveral;
  if (own.StrayPieces == 0)
  {
    return; // the usual case: every cell one component, the triples stand
  }
  const StrayComponents strays = collectStrays(pieces, components, own);
  const std::vector<StrayRegion> regions = findStrayRegions(pieces, components, strays);
  const StraySharing sharing = shareStrayRegions(pieces, strays, regions, X, Normals, Order);
  Strays = describeStrays(pieces, strays, sharing, X, Order);
  Stats.StrayComponents = static_cast<long long>(strays.Pieces.size());
  Duals = dualsWithoutStrays(Blocks, pieces, strays, sharing);
}

} // namespace cvt
