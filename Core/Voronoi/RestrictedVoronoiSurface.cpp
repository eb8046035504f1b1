#include "Voronoi/RestrictedVoronoiSurfaceImpl.h"

#include "Common/Errors.h"
#include "Integration/SpaceTriangleIntegrals.h"
#include "Voronoi/SiteNeighborhoods.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <sstream>
#include <tuple>

namespace cvt
{
using namespace surfacervd;

namespace
{
// Squared distance from p to triangle (a, b, c): the closest point by the
// Voronoi regions of the triangle's features (Ericson, Real-Time Collision
// Detection, 5.1.5).
double squaredDistanceToTriangle(
  const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c)
{
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0)
  {
    return ap.squaredNorm();
  }
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3)
  {
    return bp.squaredNorm();
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
  {
    const double v = d1 / (d1 - d3);
    return (ap - v * ab).squaredNorm();
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6)
  {
    return cp.squaredNorm();
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
  {
    const double w = d2 / (d2 - d6);
    return (ap - w * ac).squaredNorm();
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
  {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return (bp - w * (c - b)).squaredNorm();
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return (ap - v * ab - w * ac).squaredNorm();
}

// A hint to the cache that `address` will be read soon.
inline void prefetch(const void* address)
{
#if defined(__GNUC__) || defined(__clang__)
  __builtin_prefetch(address);
#else
  (void)address;
#endif
}

} // namespace


void RestrictedVoronoiSurface::Impl::prepareDensity()
{
  const std::vector<Triangle>& triangles = Domain.triangles();
  const std::vector<Point3>& v = Domain.vertices();
  FaceDensities.assign(triangles.size(), FaceDensity());
  if (Rho.kind() == Density::Kind::Constant)
  {
    for (FaceDensity& f : FaceDensities)
    {
      f.Value = Rho.constantValue();
    }
  }
  else if (Rho.kind() == Density::Kind::PiecewiseLinear)
  {
    Rho.checkVertexCount(v.size());
    const std::vector<double>& values = Rho.vertexValues();
    for (std::size_t t = 0; t < triangles.size(); ++t)
    {
      // The in-plane gradient g of the linear interpolant: g = alpha e1 +
      // beta e2 with g.e1 = rb - ra, g.e2 = rc - ra (a 2x2 Gram system).
      const Triangle& tri = triangles[t];
      const Eigen::Vector3d e1 = v[tri[1]] - v[tri[0]], e2 = v[tri[2]] - v[tri[0]];
      const double r0 = values[tri[0]], d1 = values[tri[1]] - r0, d2 = values[tri[2]] - r0;
      const double g11 = e1.dot(e1), g12 = e1.dot(e2), g22 = e2.dot(e2);
      const double det = g11 * g22 - g12 * g12;
      const double alpha = (d1 * g22 - d2 * g12) / det;
      const double beta = (d2 * g11 - d1 * g12) / det;
      FaceDensity& f = FaceDensities[t];
      f.Kind = Density::Kind::PiecewiseLinear;
      f.Value = r0;
      f.Gradient = alpha * e1 + beta * e2;
    }
  }
  else
  {
    for (FaceDensity& f : FaceDensities)
    {
      f.Kind = Density::Kind::Function;
    }
  }
}

void RestrictedVoronoiSurface::Impl::prepareTopology()
{
  // Vertex adjacency from the triangles, then a breadth-first order: a
  // vertex's walk to its nearest site starts from its parent's answer.
  const std::vector<Triangle>& triangles = Domain.triangles();
  const int nv = static_cast<int>(Domain.numberOfVertices());
  std::vector<int> offsets(nv + 1, 0), adjacent;
  for (const Triangle& t : triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      offsets[t[k] + 1] += 2;
    }
  }
  std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
  adjacent.resize(offsets.back());
  std::vector<int> fill(offsets.begin(), offsets.end() - 1);
  for (const Triangle& t : triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      adjacent[fill[t[k]]++] = t[(k + 1) % 3];
      adjacent[fill[t[k]]++] = t[(k + 2) % 3];
    }
  }
  VertexOrder.clear();
  VertexParent.assign(nv, -1);
  std::vector<char> seen(nv, 0);
  for (int root = 0; root < nv; ++root)
  {
    if (seen[root])
    {
      continue;
    }
    seen[root] = 1;
    std::size_t head = VertexOrder.size();
    VertexOrder.push_back(root);
    for (; head < VertexOrder.size(); ++head)
    {
      const int v = VertexOrder[head];
      for (int e = offsets[v]; e < offsets[v + 1]; ++e)
      {
        const int w = adjacent[e];
        if (!seen[w])
        {
          seen[w] = 1;
          VertexParent[w] = v;
          VertexOrder.push_back(w);
        }
      }
    }
  }

}

void RestrictedVoronoiSurface::Impl::validateSites(const Eigen::VectorXd& sites)
{
  if (sites.size() == 0 || sites.size() % 3 != 0)
  {
    throw InvalidSitesError("site coordinates must come in (x, y, z) triples, got " +
      std::to_string(sites.size()) + " values");
  }
  const Eigen::Index n = sites.size() / 3;
  if (n > std::numeric_limits<int>::max() / 2)
  {
    throw InvalidSitesError("too many sites: " + std::to_string(n));
  }
  // Checked and copied in parallel; the error names the first bad site.
  const bool finite = tbb::parallel_reduce(
    tbb::blocked_range<Eigen::Index>(0, n, 2048), true,
    [&](const tbb::blocked_range<Eigen::Index>& r, bool ok) {
      for (Eigen::Index i = r.begin(); i != r.end(); ++i)
      {
        ok = ok && sites.segment<3>(3 * i).allFinite();
      }
      return ok;
    },
    [](bool a, bool b) { return a && b; });
  if (!finite)
  {
    for (Eigen::Index i = 0; i < n; ++i)
    {
      if (!sites.segment<3>(3 * i).allFinite())
      {
        throw InvalidSitesError("site " + std::to_string(i) + " has a non-finite coordinate");
      }
    }
  }
  if (n != N || !Lists.built(n))
  {
    N = n;
    SeedsValid = false;
    Needed2.assign(static_cast<std::size_t>(n), FirstReach * FirstReach * Domain.area() / static_cast<double>(n));
    numberByPlace(sites);
  }
  PreviousX.swap(X); // (kept for a trial that fails)
  X.resize(static_cast<std::size_t>(n));
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, n, 2048), [&](const tbb::blocked_range<Eigen::Index>& r) {
    for (Eigen::Index k = r.begin(); k != r.end(); ++k)
    {
      X[k] = sites.segment<3>(3 * static_cast<Eigen::Index>(Order[k]));
    }
  });
}

// Order and Rank: the sites sorted by the Morton code (bits of x, y, z
// interleaved) of their position on a 2^20 grid over their box, ties by
// index.
void RestrictedVoronoiSurface::Impl::numberByPlace(const Eigen::VectorXd& sites)
{
  const Eigen::Index n = sites.size() / 3;
  Eigen::Vector3d low = sites.segment<3>(0), high = low;
  for (Eigen::Index i = 1; i < n; ++i)
  {
    low = low.cwiseMin(sites.segment<3>(3 * i));
    high = high.cwiseMax(sites.segment<3>(3 * i));
  }
  const Eigen::Vector3d extent = (high - low).cwiseMax(Eigen::Vector3d::Constant(1e-300));
  const auto spread = [](std::uint64_t v) {
    // v's 21 bits to every third bit.
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
  };
  std::vector<std::pair<std::uint64_t, int>> keys(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
  {
    std::uint64_t code = 0;
    for (int a = 0; a < 3; ++a)
    {
      const double u = (sites[3 * i + a] - low[a]) / extent[a] * 1048575.0;
      code |= spread(static_cast<std::uint64_t>(std::min(std::max(u, 0.0), 1048575.0))) << a;
    }
    keys[i] = { code, static_cast<int>(i) };
  }
  std::sort(keys.begin(), keys.end());
  Order.resize(static_cast<std::size_t>(n));
  Rank.resize(static_cast<std::size_t>(n));
  for (Eigen::Index k = 0; k < n; ++k)
  {
    Order[k] = keys[k].second;
    Rank[keys[k].second] = static_cast<int>(k);
  }
  Lists.setSiteNames(Order);
}

// New neighbour lists for `sites` (all sites when none are built yet),
// reaching beyond what their cells needed at the last evaluation (Needed2,
// raised by the caller for lists found short) by ListMargin and a skin of
// ListSkin cell sizes.
double RestrictedVoronoiSurface::Impl::listReach2(Eigen::Index i) const
{
  const double cellArea = Areas.size() == N && Areas[Order[i]] > 0.0 ? Areas[Order[i]] : Domain.area() / static_cast<double>(N);
  const double r = ListMargin * std::sqrt(Needed2[i]) + ListSkin * std::sqrt(cellArea);
  return r * r;
}

void RestrictedVoronoiSurface::Impl::rebuildLists(const std::vector<int>& sites)
{
  const Eigen::Index n = N;
  std::vector<double> radius2(static_cast<std::size_t>(n), 0.0);
  const auto reach = [&](Eigen::Index i) { radius2[i] = listReach2(i); };
  if (!Lists.built(n))
  {
    for (Eigen::Index i = 0; i < n; ++i)
    {
      reach(i);
    }
    Lists.build(X, radius2, MinimumListSize);
  }
  else
  {
    for (int i : sites)
    {
      reach(i);
    }
    Lists.rebuild(X, sites, radius2, MinimumListSize);
  }
  ++Stats.ListRebuilds;
}

int RestrictedVoronoiSurface::Impl::nearestSite(const Eigen::Vector3d& q, int s) const
{
  double best = (q - X[s]).squaredNorm();
  for (;;)
  {
    int next = -1;
    for (int e = Lists.begin(s); e < Lists.end(s); ++e)
    {
      const int j = Lists.site(e);
      const double d = (q - X[j]).squaredNorm();
      if (d < best)
      {
        best = d;
        next = j;
      }
    }
    if (next < 0)
    {
      return s;
    }
    s = next;
  }
}

void RestrictedVoronoiSurface::Impl::locateVertices()
{
  const std::vector<Point3>& v = Domain.vertices();
  const int nv = static_cast<int>(v.size());
  const bool walked = SeedsValid; // else the seeds are found here, serially
  if (!SeedsValid)
  {
    VertexSeeds.assign(nv, 0);
    for (int vertex : VertexOrder)
    {
      const int start = VertexParent[vertex] >= 0 ? VertexSeeds[VertexParent[vertex]] : 0;
      VertexSeeds[vertex] = nearestSite(v[vertex], start);
    }
    SeedsValid = true;
  }
  SeedCertain.resize(static_cast<std::size_t>(nv));
  const auto certain = [&](int vertex) {
    const int site = VertexSeeds[vertex];
    SeedCertain[vertex] = 4.0 * (v[vertex] - X[site]).squaredNorm() <= Lists.guaranteed2(site);
  };
  // One parallel pass: the walk from the last answer, then its certainty.
  tbb::parallel_for(tbb::blocked_range<int>(0, nv, 1024), [&](const tbb::blocked_range<int>& r) {
    for (int vertex = r.begin(); vertex != r.end(); ++vertex)
    {
      if (walked)
      {
        VertexSeeds[vertex] = nearestSite(v[vertex], VertexSeeds[vertex]);
      }
      certain(vertex);
    }
  });
}

// The piece of cell i on triangle t into scratch.Current; false when empty.
bool RestrictedVoronoiSurface::Impl::clipCell(int t, int i, Scratch& s) const
{
  // In coordinates relative to x_i: the bisector planes and the energy need
  // only differences, and the polygon's radius around x_i is |p|.
  const Triangle& tri = Triangles[t];
  const std::vector<Point3>& v = Vertices;
  const Eigen::Vector3d& xi = X[i];
  s.Current.prepare(3);
  s.Current.push(v[tri[0]] - xi, -1);
  s.Current.push(v[tri[1]] - xi, -2);
  s.Current.push(v[tri[2]] - xi, -3);
  double radius2 = std::max({ s.Current[0].Norm2, s.Current[1].Norm2, s.Current[2].Norm2 });
  // Raw arrays: the polygons' stores could alias the vectors' pointers.
  const double* distances2 = Lists.distances2();
  const int* sites = Lists.sites();
  const Eigen::Vector3d* x = X.data();
  const int end = Lists.end(i);
  for (int e = Lists.begin(i); e < end; ++e)
  {
    // The bisector is at distance |x_j - x_i| / 2 from x_i: beyond the
    // polygon's radius it cannot cut, nor can any farther neighbour's.
    const double d2 = distances2[e];
    if (d2 > 4.0 * radius2)
    {
      break;
    }
    const int j = sites[e];
    const Eigen::Vector3d normal = x[j] - xi; // bitwise the x_j - x_i of d2
    if (clipByBisector(s.Current, s.Next, s.Side, normal, 0.5 * d2, j, radius2))
    {
      s.Current.swap(s.Next);
      if (s.Current.empty())
      {
        // Each bisector half-space contains the cell: empty is final.
        s.Needed2 = 0.0;
        s.Certified = true;
        return false;
      }
    }
  }
  // Exact only if every site within 2R is listed; otherwise the piece may
  // be too large (never too small) and the list too short.
  s.Needed2 = 4.0 * radius2;
  s.Certified = s.Needed2 <= Lists.guaranteed2(i);
  return true;
}

void RestrictedVoronoiSurface::Impl::recordPiece(
  int t, int i, const Polygon& polygon, const Request& request, Block& block) const
{
  const Triangle& tri = Triangles[t];
  const std::vector<Point3>& v = Vertices;
  const Eigen::Vector3d& normal = Normals[t];
  const FaceDensity& rho = FaceDensities[t];
  const Eigen::Vector3d& xi = X[i];
  PieceRecord record;
  record.Site = i;
  record.Face = t;
  record.Area = 0.0;
  record.Needed2 = 0.0; // set by the caller, who knows the clipping reach
  // The polygon is relative to x_i: energies need nothing more, moments
  // get m x_i added at the end, rho is evaluated at p + x_i.
  const Eigen::Vector3d& p0 = polygon[0].P;
  if (rho.Kind == Density::Kind::Constant)
  {
    // integrateSpaceTriangleConstant about the origin (x_i), with the
    // |p|^2 the clip computed: the same operations, the same values.
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k)
    {
      const Eigen::Vector3d& p1 = polygon[k].P;
      const Eigen::Vector3d& p2 = polygon[k + 1].P;
      const double area = 0.5 * normal.dot((p1 - p0).cross(p2 - p0));
      record.Area += area;
      const double m = rho.Value * area;
      record.Moments.Mass += m;
      record.Moments.Moment += (m / 3.0) * (p0 + p1 + p2);
      record.Moments.Energy += (m / 6.0) *
        (polygon[0].Norm2 + polygon[k].Norm2 + polygon[k + 1].Norm2 + p0.dot(p1) + p1.dot(p2) + p2.dot(p0));
    }
  }
  else
  {
    const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
    const double base = rho.Value + rho.Gradient.dot(xi - v[tri[0]]);
    const auto linear = [&](const Eigen::Vector3d& p) { return base + rho.Gradient.dot(p); };
    const double r0 = rho.Kind == Density::Kind::PiecewiseLinear ? linear(p0) : 0.0;
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k)
    {
      const Eigen::Vector3d& p1 = polygon[k].P;
      const Eigen::Vector3d& p2 = polygon[k + 1].P;
      const double area = 0.5 * normal.dot((p1 - p0).cross(p2 - p0));
      record.Area += area;
      if (rho.Kind == Density::Kind::PiecewiseLinear)
      {
        integrateSpaceTriangleLinear(p0, p1, p2, area, r0, linear(p1), linear(p2), zero, record.Moments);
      }
      else
      {
        // Quadrature points in space, moments about the origin: undo the
        // shift that is added below.
        SpaceMoments absolute;
        integrateSpaceTriangleQuadrature(p0 + xi, p1 + xi, p2 + xi, area, xi, Rho, Rho.subdivisions(), absolute);
        absolute.Moment -= absolute.Mass * xi;
        record.Moments += absolute;
      }
    }
  }
  record.Moments.Moment += record.Moments.Mass * xi;
  // The face the site lies on has it in its plane; the exact distance to
  // the triangle is needed only for such faces (the plane distance, a
  // lower bound, tells the others apart).
  const double planeDistance = normal.dot(xi - v[tri[0]]);
  record.FaceDistance2 = planeDistance * planeDistance;
  if (record.FaceDistance2 <= 1e-12 * FaceAreas[t])
  {
    record.FaceDistance2 = squaredDistanceToTriangle(xi, v[tri[0]], v[tri[1]], v[tri[2]]);
  }
  record.Loop = -1;
  for (const PolygonVertex* p = HasBoundary ? polygon.begin() : polygon.end(); p != polygon.end(); ++p)
  {
    if (p->Label < 0)
    {
      const int loop = EdgeLoops[t][-1 - p->Label];
      if (loop >= 0 && (record.Loop < 0 || loop < record.Loop))
      {
        record.Loop = loop;
      }
    }
  }
  block.Pieces.push_back(record);
  block.Sites.push_back(i);
  if (request.Pieces)
  {
    std::vector<Point3> points;
    points.reserve(polygon.size());
    for (const PolygonVertex& p : polygon)
    {
      points.push_back(p.P + xi);
    }
    block.Polygons.push_back(std::move(points));
  }
  if (request.DualTriangles)
  {
    // Where the edge into vertex k lies on the bisector with j and the edge
    // out of it on the bisector with l, cells i, j, l meet; walking the
    // piece counter-clockwise, (i, j, l) is counter-clockwise too.
    const std::size_t m = polygon.size();
    for (std::size_t k = 0; k < m; ++k)
    {
      const int in = polygon[k == 0 ? m - 1 : k - 1].Label;
      const int out = polygon[k].Label;
      if (in >= 0 && out >= 0 && in != out)
      {
        std::array<int, 3> dual = { Order[i], Order[in], Order[out] }; // the caller's numbers
        std::rotate(dual.begin(), std::min_element(dual.begin(), dual.end()), dual.end());
        block.Duals.push_back(dual);
        block.Corners.push_back({ t, i, in, out });
      }
    }
    unsigned char meshEdges = 0;
    block.BorderBegin.push_back(static_cast<int>(block.Borders.size()));
    for (std::size_t k = 0; k < m; ++k)
    {
      const int label = polygon[k].Label;
      if (label < 0)
      {
        meshEdges |= static_cast<unsigned char>(1u << (-1 - label));
      }
      block.Borders.emplace_back(label, (polygon[k + 1 == m ? 0 : k + 1].P - polygon[k].P).norm());
      block.Outline.push_back(polygon[k].P + xi);
    }
    block.MeshEdges.push_back(meshEdges);
  }
}

void RestrictedVoronoiSurface::Impl::processTriangle(
  int t, const Request& request, Block& block, Scratch& s) const
{
  const Triangle& tri = Triangles[t];
  const double faceArea = FaceAreas[t];
  ++s.StampValue;
  s.Stack.clear();
  s.Visited.clear();
  const auto push = [&](int site) {
    if (s.Stamp[site] != s.StampValue)
    {
      // The site's list and position are read when it is popped, soon:
      // fetch them now (sites are not numbered by place, so they are
      // rarely in cache: 6% of an evaluation on the bunny).
      prefetch(Lists.distances2() + Lists.begin(site));
      prefetch(Lists.sites() + Lists.begin(site));
      prefetch(X.data() + site);
      s.Stamp[site] = s.StampValue;
      s.Stack.push_back(site);
      s.Visited.push_back(site);
    }
  };
  // A triangle whose corners all lie in cell i lies in it (cells are
  // convex): the piece is the triangle, no other cell meets it. Clipping
  // would find the same (no bisector cuts), so this is only a shortcut.
  const int i0 = VertexSeeds[tri[0]];
  if (i0 == VertexSeeds[tri[1]] && i0 == VertexSeeds[tri[2]] && SeedCertain[tri[0]] &&
    SeedCertain[tri[1]] && SeedCertain[tri[2]])
  {
    const std::vector<Point3>& v = Vertices;
    const Eigen::Vector3d& xi = X[i0];
    s.Current.prepare(3);
    s.Current.push(v[tri[0]] - xi, -1);
    s.Current.push(v[tri[1]] - xi, -2);
    s.Current.push(v[tri[2]] - xi, -3);
    recordPiece(t, i0, s.Current, request, block);
    block.Pieces.back().Needed2 = 4.0 *
      std::max({ s.Current[0].Norm2, s.Current[1].Norm2, s.Current[2].Norm2 });
    return;
  }
  // The nearest sites of the corners: their pieces contain the corners.
  for (int k = 0; k < 3; ++k)
  {
    push(VertexSeeds[tri[k]]);
  }
  double covered = 0.0;
  const auto flood = [&]() {
    while (!s.Stack.empty())
    {
      const int i = s.Stack.back();
      s.Stack.pop_back();
      if (!clipCell(t, i, s))
      {
        continue;
      }
      if (!s.Certified)
      {
        block.ShortLists.emplace_back(i, s.Needed2);
      }
      const std::size_t before = block.Pieces.size();
      recordPiece(t, i, s.Current, request, block);
      block.Pieces.back().Needed2 = s.Needed2;
      const double area = block.Pieces.back().Area;
      if (!(area > 0.0))
      {
        // A degenerate sliver: nothing to integrate, nothing to cross.
        block.Pieces.resize(before);
        block.Sites.resize(before);
        if (request.Pieces)
        {
          block.Polygons.resize(before);
        }
        if (request.DualTriangles)
        {
          // (Its RVD vertices stay, as its dual triples do.)
          block.Borders.resize(static_cast<std::size_t>(block.BorderBegin[before]));
          block.Outline.resize(block.Borders.size());
          block.BorderBegin.resize(before);
          block.MeshEdges.resize(before);
        }
        continue;
      }
      covered += area;
      for (const PolygonVertex& p : s.Current)
      {
        if (p.Label >= 0)
        {
          push(p.Label);
        }
      }
    }
  };
  flood();
  // A seed whose piece is empty (a corner on a cell boundary) or rounding
  // hiding a piece behind a degenerate one: then also try the listed
  // neighbours of every site tried so far (twice at most).
  for (int round = 0; round < 2 && !(std::abs(covered - faceArea) <= CoverageTolerance * faceArea);
       ++round)
  {
    if (round == 0)
    {
      ++block.WideSearches;
    }
    const std::vector<int> tried = s.Visited;
    for (int i : tried)
    {
      for (int e = Lists.begin(i); e < Lists.end(i); ++e)
      {
        push(Lists.site(e));
      }
    }
    flood();
  }
  if (!(std::abs(covered - faceArea) <= CoverageTolerance * faceArea))
  {
    ++block.Incomplete;
  }
}

void RestrictedVoronoiSurface::Impl::gather(const Request& request)
{
  const Eigen::Index n = N;
  Masses.resize(n);
  Energies.resize(n);
  Areas.resize(n);
  Centroids.resize(3 * n);
  SiteFaces.resize(static_cast<std::size_t>(n));
  Contacts.resize(static_cast<std::size_t>(n));
  Needed2.resize(static_cast<std::size_t>(n));
  // Each site's pieces are summed in block order, whichever range of sites
  // a thread sums: the sums do not depend on the number of ranges (one per
  // thread), and the ranges run in parallel.
  const int ranges = static_cast<int>(std::max<Eigen::Index>(
    1, std::min<Eigen::Index>(tbb::this_task_arena::max_concurrency(), n / 256)));
  if (GatherDistances.size() < static_cast<std::size_t>(ranges))
  {
    GatherDistances.resize(static_cast<std::size_t>(ranges));
    GatherMoments.resize(static_cast<std::size_t>(ranges));
  }
  tbb::parallel_for(0, ranges, [&](int q) {
    const int low = static_cast<int>(n * q / ranges), high = static_cast<int>(n * (q + 1) / ranges);
    // Per-range storage kept between evaluations (allocated each time, it
    // was paged in again and again).
    std::vector<double>& faceDistance = GatherDistances[q];
    std::vector<Eigen::Vector3d>& moments = GatherMoments[q];
    faceDistance.assign(static_cast<std::size_t>(high - low), std::numeric_limits<double>::infinity());
    moments.assign(static_cast<std::size_t>(high - low), Eigen::Vector3d::Zero());
    // Sums over inside numbers [low, high), stored at the caller's.
    for (int i = low; i < high; ++i)
    {
      const int e = Order[i];
      Masses[e] = Energies[e] = Areas[e] = Needed2[i] = 0.0;
      SiteFaces[e] = Contacts[e] = -1;
    }
    for (const Block& block : Blocks)
    {
      for (std::size_t k = 0; k < block.Sites.size(); ++k)
      {
        const int site = block.Sites[k];
        if (site < low || site >= high)
        {
          continue;
        }
        const PieceRecord& r = block.Pieces[k];
        const int e = Order[site];
        Masses[e] += r.Moments.Mass;
        moments[site - low] += r.Moments.Moment;
        Energies[e] += r.Moments.Energy;
        Areas[e] += r.Area;
        Needed2[site] = std::max(Needed2[site], r.Needed2);
        if (r.Loop >= 0 && (Contacts[e] < 0 || r.Loop < Contacts[e]))
        {
          Contacts[e] = r.Loop;
        }
        if (r.FaceDistance2 < faceDistance[site - low])
        {
          faceDistance[site - low] = r.FaceDistance2;
          SiteFaces[e] = r.Face;
        }
      }
    }
    for (int i = low; i < high; ++i)
    {
      const int e = Order[i];
      Centroids.segment<3>(3 * e) = Masses[e] > 0.0 ? Eigen::Vector3d(moments[i - low] / Masses[e]) : X[i];
    }
  });
  Pieces.clear();
  Duals.clear();
  long long pieces = 0;
  for (const Block& block : Blocks)
  {
    pieces += static_cast<long long>(block.Pieces.size());
    Stats.WideSearches += block.WideSearches;
    Stats.IncompleteTriangles += block.Incomplete;
    if (request.Pieces)
    {
      for (std::size_t k = 0; k < block.Pieces.size(); ++k)
      {
        const PieceRecord& r = block.Pieces[k];
        CellPiece piece;
        piece.Site = Order[r.Site];
        piece.Face = r.Face;
        piece.Vertices = block.Polygons[k];
        piece.Mass = r.Moments.Mass;
        piece.Centroid = r.Moments.Mass > 0.0 ? Point3(r.Moments.Moment / r.Moments.Mass)
                                              : piece.Vertices.front();
        piece.Energy = r.Moments.Energy;
        Pieces.push_back(std::move(piece));
      }
    }
    if (request.DualTriangles)
    {
      Duals.insert(Duals.end(), block.Duals.begin(), block.Duals.end());
    }
  }
  Stats.Pieces = pieces;
  TotalEnergy = Energies.sum();
  Strays.clear();
  Stats.SitesWithSeveralComponents = Stats.StrayComponents = 0;
  if (request.DualTriangles)
  {
    separateComponents(); // replaces Duals where a cell has stray components
    std::sort(Duals.begin(), Duals.end());
    Duals.erase(std::unique(Duals.begin(), Duals.end()), Duals.end());
  }
}


RestrictedVoronoiSurface::RestrictedVoronoiSurface(const SurfaceDomain& domain, const Density& density)
  : Internals(std::make_unique<Impl>(domain, density))
{
  Internals->prepareDensity();
  Internals->prepareTopology();
}

RestrictedVoronoiSurface::~RestrictedVoronoiSurface() = default;

// Computes the blocks named (all of them when `blocks` is empty).
void RestrictedVoronoiSurface::Impl::computeBlocks(const Request& request, const std::vector<int>& blocks)
{
  const int nt = static_cast<int>(Domain.numberOfTriangles());
  if (blocks.empty())
  {
    Blocks.resize(static_cast<std::size_t>((nt + TrianglesPerBlock - 1) / TrianglesPerBlock));
  }
  const int count = blocks.empty() ? static_cast<int>(Blocks.size()) : static_cast<int>(blocks.size());
  const auto run = [&](const tbb::blocked_range<int>& r) {
    Scratch& s = Scratches.local();
    if (s.Stamp.size() != static_cast<std::size_t>(N))
    {
      s.Stamp.assign(static_cast<std::size_t>(N), 0);
      s.StampValue = 0;
    }
    for (int m = r.begin(); m != r.end(); ++m)
    {
      const int b = blocks.empty() ? m : blocks[m];
      Block& block = Blocks[b];
      block.Pieces.clear();
      block.Sites.clear();
      block.Polygons.clear();
      block.Duals.clear();
      block.MeshEdges.clear();
      block.BorderBegin.clear();
      block.Borders.clear();
      block.Outline.clear();
      block.Corners.clear();
      block.ShortLists.clear();
      block.WideSearches = block.Incomplete = 0;
      const int end = std::min(nt, (b + 1) * TrianglesPerBlock);
      for (int t = b * TrianglesPerBlock; t < end; ++t)
      {
        processTriangle(t, request, block, s);
      }
    }
  };
  if (Rho.kind() == Density::Kind::Function && !Rho.threadSafe())
  {
    run(tbb::blocked_range<int>(0, count));
  }
  else
  {
    tbb::parallel_for(tbb::blocked_range<int>(0, count), run);
  }
}

void RestrictedVoronoiSurface::compute(const Eigen::VectorXd& sites, const Request& request)
{
  Impl& d = *Internals;
  d.validateSites(sites);
  const bool kept = d.Lists.built(d.N);
  if (kept)
  {
    try
    {
      // The sites moved: keep the lists, but renew those predicted to fall
      // short (their cell needed, at the last evaluation, about as much as
      // they now guarantee) and those far longer than their cell needs.
      d.Lists.update(d.X);
      std::vector<int> renew;
      for (Eigen::Index i = 0; i < d.N; ++i)
      {
        const double guaranteed2 = d.Lists.guaranteed2(i);
        const bool overlong = std::isfinite(guaranteed2) &&
          d.Lists.end(i) - d.Lists.begin(i) > 2 * MinimumListSize &&
          guaranteed2 > OverlongFactor * d.listReach2(i);
        if (ListMargin * ListMargin * d.Needed2[i] > guaranteed2 || overlong)
        {
          renew.push_back(static_cast<int>(i));
        }
      }
      if (!renew.empty())
      {
        d.rebuildLists(renew);
      }
    }
    catch (const InvalidSitesError&)
    {
      // Coincident sites (an optimizer's trial step that projected two
      // sites on one point): back to the last sites, whose lists, seeds and
      // reaches all stand. Starting afresh instead made the next
      // evaluations cost several first ones (on a CT surface whose tiny
      // boundary loops crowded sites, most of a remesh's time).
      d.X.swap(d.PreviousX);
      if (d.Lists.positions() != d.X)
      {
        d.Lists.update(d.X); // a renewal found them: the lists are at the trial's
      }
      throw;
    }
  }
  try
  {
    if (!kept)
    {
      d.rebuildLists({});
    }
    d.locateVertices();
    // A list shorter than a cell needs shows when the cell is clipped: then
    // rebuild the lists with more reach and compute again the blocks where
    // it showed. The piece clipped by too few bisectors is larger than the
    // true one, so its radius is enough; growing by ShortListGrowth at most
    // keeps a piece the size of a coarse triangle from listing most of the
    // sites. The other blocks stand: their pieces were clipped by every
    // site within twice their radius, and no farther site can cut (the
    // security radius), whatever the lists hold beyond that.
    std::vector<int> blocks; // all of them, at the first pass
    for (int pass = 0;; ++pass)
    {
      d.computeBlocks(request, blocks);
      std::vector<int> shortLists;
      blocks.clear();
      for (std::size_t b = 0; b < d.Blocks.size(); ++b)
      {
        const Block& block = d.Blocks[b];
        for (const auto& [site, needed2] : block.ShortLists)
        {
          const double grown = std::min(needed2, ShortListGrowth * std::max(d.Lists.guaranteed2(site), 0.0));
          d.Needed2[site] = std::max(d.Needed2[site], grown);
          shortLists.push_back(site);
        }
        if (!block.ShortLists.empty())
        {
          blocks.push_back(static_cast<int>(b));
        }
      }
      if (shortLists.empty())
      {
        break;
      }
      if (pass == MaximumShortListPasses)
      {
        throw NumericalError("restricted Voronoi diagram: neighbour lists keep falling short");
      }
      std::sort(shortLists.begin(), shortLists.end());
      shortLists.erase(std::unique(shortLists.begin(), shortLists.end()), shortLists.end());
      ++d.Stats.ShortListPasses;
      d.rebuildLists(shortLists);
      d.locateVertices();
    }
  }
  catch (const Error&)
  {
    // Leave no half-updated state behind: the next compute starts afresh.
    d.SeedsValid = false;
    d.N = 0;
    throw;
  }
  ++d.Stats.Evaluations;
  d.Stats.ListsBuilt = d.Lists.listsBuilt();
  d.Stats.ListEntries = d.N > 0 ? d.Lists.end(d.N - 1) : 0;
  d.gather(request);
}

Eigen::Index RestrictedVoronoiSurface::numberOfSites() const
{
  return Internals->N;
}
double RestrictedVoronoiSurface::energy() const
{
  return Internals->TotalEnergy;
}
const Eigen::VectorXd& RestrictedVoronoiSurface::masses() const
{
  return Internals->Masses;
}
const Eigen::VectorXd& RestrictedVoronoiSurface::centroids() const
{
  return Internals->Centroids;
}
const Eigen::VectorXd& RestrictedVoronoiSurface::energies() const
{
  return Internals->Energies;
}
const Eigen::VectorXd& RestrictedVoronoiSurface::areas() const
{
  return Internals->Areas;
}
const std::vector<int>& RestrictedVoronoiSurface::siteFaces() const
{
  return Internals->SiteFaces;
}
const std::vector<int>& RestrictedVoronoiSurface::boundaryContacts() const
{
  return Internals->Contacts;
}
const std::vector<RestrictedVoronoiSurface::CellPiece>& RestrictedVoronoiSurface::cellPieces() const
{
  return Internals->Pieces;
}
const std::vector<std::array<int, 3>>& RestrictedVoronoiSurface::dualTriangles() const
{
  return Internals->Duals;
}
const std::vector<RestrictedVoronoiSurface::StrayComponent>& RestrictedVoronoiSurface::strayComponents() const
{
  return Internals->Strays;
}
const RestrictedVoronoiSurface::Statistics& RestrictedVoronoiSurface::statistics() const
{
  return Internals->Stats;
}

void RestrictedVoronoiSurface::gradient(Eigen::VectorXd& g) const
{
  const Impl& d = *Internals;
  g.resize(3 * d.N);
  for (Eigen::Index i = 0; i < d.N; ++i)
  {
    g.segment<3>(3 * i) = 2.0 * d.Masses[i] * (d.X[d.Rank[i]] - d.Centroids.segment<3>(3 * i));
  }
}

} // namespace cvt
