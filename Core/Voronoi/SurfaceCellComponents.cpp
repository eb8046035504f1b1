// The connected components of the restricted Voronoi cells on a surface
// and the dual triangles without the strays (RestrictedVoronoiSurface.h
// says why): a part of RestrictedVoronoiSurface::Impl, in a file of its own.
#include "Voronoi/RestrictedVoronoiSurfaceImpl.h"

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
// Union-find over integers, path halving. Uniting keeps the smaller root,
// so a set's root is its smallest member whatever the order of the unions:
// components come out in the order of their first piece.
class DisjointSets
{
public:
  explicit DisjointSets(std::size_t n) : Parent(n) { std::iota(Parent.begin(), Parent.end(), 0); }
  int find(int x)
  {
    while (Parent[x] != x)
    {
      Parent[x] = Parent[Parent[x]];
      x = Parent[x];
    }
    return x;
  }
  void unite(int a, int b)
  {
    a = find(a);
    b = find(b);
    if (a != b)
    {
      Parent[std::max(a, b)] = std::min(a, b);
    }
  }

private:
  std::vector<int> Parent;
};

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
// face it lies on, for a site on the surface), as siteFaces() chooses, so
// that the energy's cell and the remesh's vertex agree. Root[i] is its
// root, -1 for an empty cell. The counts say whether there is anything to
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
  // Sharing a stray region: its site x taken out, the region belongs to the
  // sites whose own pieces border it: each point to the nearest of them.
  // Points on the region's border with such
  // a site b are equidistant to x and b and nearer to them than to any
  // other site, so b's part of the region continues b's own piece, and the
  // region's corners (x, b, c) vanish (b and c meet along their bisector
  // into the region); the new RVD vertices are the corners of the parts
  // inside the pieces. This is the diagram of the sheet's own sites, the
  // other sheet's left out: no triangle joins the two.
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
  std::vector<std::vector<std::pair<int, double>>> componentShares(strays.Pieces.size());
  for (const StrayRegion& region : regions)
  {
    const std::vector<int>& candidates = region.Sites;
    for (int p : region.Pieces)
    {
      const auto [begin, end, polygon] = pieces.edgesOf(p);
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
      const Eigen::Vector3d& normal = Normals[pieces.Face[p]];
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
        auto& share = componentShares[strays.ComponentOf[p]];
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
  for (std::size_t c = 0; c < strays.Pieces.size(); ++c)
  {
    StrayComponent component;
    component.Site = Order[pieces.Site[strays.Pieces[c].front()]];
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    for (int p : strays.Pieces[c])
    {
      component.Area += pieces.record(p).Area;
      component.Mass += pieces.record(p).Moments.Mass;
      m += pieces.record(p).Moments.Moment;
    }
    const auto& share = componentShares[c];
    if (!share.empty())
    {
      component.Owner = Order[std::max_element(share.begin(), share.end(), [](const auto& a, const auto& b) {
        return a.second < b.second || (a.second == b.second && a.first > b.first);
      })->first];
    }
    component.Centroid = component.Mass > 0.0 ? Point3(m / component.Mass) : Point3(X[pieces.Site[strays.Pieces[c].front()]]);
    Strays.push_back(component);
  }
  Stats.StrayComponents = static_cast<long long>(strays.Pieces.size());
  // The triples: those of RVD vertices where no stray piece meets, and the
  // new ones (a sliver's piece, dropped, counts as its site's own).
  const auto strayAt = [&](int i, int f) {
    const int p = pieces.pieceOf(i, f);
    return p >= 0 && strays.isStray(p);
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
