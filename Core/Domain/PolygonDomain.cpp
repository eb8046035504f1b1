// PolygonDomain: reading the loops (LoopTriangulation.h, EvenOddBoundary.h)
// or a given triangulation, the convex partition (ConvexPartition.h), and
// the grids that make point location and part queries O(1).
#include "Domain/PolygonDomain.h"

#include "Common/Errors.h"
#include "Domain/ConvexPartition.h"
#include "Domain/EvenOddBoundary.h"
#include "Domain/LoopTriangulation.h"
#include "Domain/PlanarPredicates.h"
#include "Domain/TriangleAdjacency.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <mutex>
#include <numeric>
#include <sstream>
#include <string>

namespace cvt
{
namespace
{

using namespace planar;

using Triangle = std::array<int, 3>;

// ---------------------------------------------------------------------------
// Uniform grids

/// A uniform grid over a box. cellX/cellY are monotone in their argument
/// (floating-point subtraction, multiplication and truncation are), so the
/// cells of a box's corners bracket the cell of every point in the box.
struct GridFrame
{
  Point2 Lo = Point2::Zero();
  double InvX = 1, InvY = 1, CellX = 1, CellY = 1;
  int Nx = 1, Ny = 1;

  void setup(const Point2& lo, const Point2& hi, long long targetCells)
  {
    Lo = lo;
    const double w = hi.x() > lo.x() ? hi.x() - lo.x() : 1.0;
    const double h = hi.y() > lo.y() ? hi.y() - lo.y() : 1.0;
    targetCells = std::max<long long>(1, targetCells);
    const double cap = static_cast<double>(targetCells);
    Nx = static_cast<int>(std::clamp(std::round(std::sqrt(cap * w / h)), 1.0, cap));
    Ny = static_cast<int>(std::clamp(std::round(cap / Nx), 1.0, cap));
    CellX = w / Nx;
    CellY = h / Ny;
    InvX = Nx / w;
    InvY = Ny / h;
  }
  int cellX(double x) const
  {
    const double t = (x - Lo.x()) * InvX;
    if (!(t > 0))
    {
      return 0; // also NaN
    }
    return t >= Nx ? Nx - 1 : static_cast<int>(t);
  }
  int cellY(double y) const
  {
    const double t = (y - Lo.y()) * InvY;
    if (!(t > 0))
    {
      return 0;
    }
    return t >= Ny ? Ny - 1 : static_cast<int>(t);
  }
  std::size_t cells() const { return static_cast<std::size_t>(Nx) * Ny; }
  std::size_t index(int ix, int iy) const { return static_cast<std::size_t>(iy) * Nx + ix; }
  Point2 cellLower(int ix, int iy) const { return Lo + Point2(ix * CellX, iy * CellY); }
  Point2 cellUpper(int ix, int iy) const { return Lo + Point2((ix + 1) * CellX, (iy + 1) * CellY); }
};

/// Point location: every cell lists the triangles that may meet it, and is
/// known to be entirely inside, entirely outside, or crossed by the boundary.
struct TriangleGrid
{
  enum State : std::uint8_t
  {
    Outside = 0,
    Inside = 1,
    Mixed = 2
  };
  GridFrame Frame;
  std::vector<int> CellStart;
  std::vector<int> CellTriangles;
  std::vector<std::uint8_t> CellState;
  /// Per cell: how many cells from it on, in +x along its row, are Inside
  /// (saturating at 255), so that a box is tested in one look-up per row.
  std::vector<std::uint8_t> InsideRun;

  void build(const std::vector<Point2>& V, const std::vector<Triangle>& T,
    const std::vector<std::array<int, 2>>& boundary, const Point2& lo, const Point2& hi)
  {
    Frame.setup(lo, hi, std::clamp<long long>(4 * static_cast<long long>(T.size()), 1 << 14, 1 << 22));
    // Margin of the conservative tests: far above rounding, far below a cell.
    const double scale = std::max({ std::abs(lo.x()), std::abs(lo.y()), std::abs(hi.x()), std::abs(hi.y()) });
    const double margin = 1e-3 * std::min(Frame.CellX, Frame.CellY) + 1e-12 * scale;
    // Conservative rasterisation of a convex polygon (triangle or segment):
    // row by row, the x-extent of its intersection with the row's band,
    // widened by the margin. Cost ~ cells covered, not bounding-box cells.
    auto forCellsOf = [&](const Point2* const* p, int n, auto&& visit) {
      double ylo = p[0]->y(), yhi = p[0]->y();
      for (int k = 1; k < n; ++k)
      {
        ylo = std::min(ylo, p[k]->y());
        yhi = std::max(yhi, p[k]->y());
      }
      for (int iy = Frame.cellY(ylo - margin); iy <= Frame.cellY(yhi + margin); ++iy)
      {
        const double lo = std::max(ylo, Frame.cellLower(0, iy).y() - margin);
        const double hi = std::min(yhi, Frame.cellUpper(0, iy).y() + margin);
        double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo;
        for (int k = 0; k < n; ++k)
        {
          const Point2& a = *p[k];
          const Point2& b = *p[(k + 1) % n];
          if (std::max(a.y(), b.y()) < lo || std::min(a.y(), b.y()) > hi)
          {
            continue;
          }
          double t0 = 0, t1 = 1;
          if (a.y() != b.y())
          {
            t0 = std::clamp((lo - a.y()) / (b.y() - a.y()), 0.0, 1.0);
            t1 = std::clamp((hi - a.y()) / (b.y() - a.y()), 0.0, 1.0);
          }
          for (const double t : { t0, t1 })
          {
            const double x = a.x() + t * (b.x() - a.x());
            xlo = std::min(xlo, x);
            xhi = std::max(xhi, x);
          }
        }
        if (!(xlo <= xhi))
        {
          continue;
        }
        for (int ix = Frame.cellX(xlo - margin); ix <= Frame.cellX(xhi + margin); ++ix)
        {
          visit(Frame.index(ix, iy));
        }
      }
    };
    auto forCellsOfTriangle = [&](int t, auto&& visit) {
      const Point2* corners[3] = { &V[T[t][0]], &V[T[t][1]], &V[T[t][2]] };
      forCellsOf(corners, 3, visit);
    };
    CellStart.assign(Frame.cells() + 1, 0);
    for (int t = 0; t < static_cast<int>(T.size()); ++t)
    {
      forCellsOfTriangle(t, [&](std::size_t cell) { ++CellStart[cell + 1]; });
    }
    std::partial_sum(CellStart.begin(), CellStart.end(), CellStart.begin());
    CellTriangles.resize(CellStart.back());
    std::vector<int> fill(CellStart.begin(), CellStart.end() - 1);
    for (int t = 0; t < static_cast<int>(T.size()); ++t)
    {
      forCellsOfTriangle(t, [&](std::size_t cell) { CellTriangles[fill[cell]++] = t; });
    }

    CellState.assign(Frame.cells(), Outside);
    std::vector<char> crossed(Frame.cells(), 0);
    for (const auto& e : boundary)
    {
      const Point2* ends[2] = { &V[e[0]], &V[e[1]] };
      forCellsOf(ends, 2, [&](std::size_t cell) { crossed[cell] = 1; });
    }
    for (int iy = 0; iy < Frame.Ny; ++iy)
    {
      for (int ix = 0; ix < Frame.Nx; ++ix)
      {
        const std::size_t cell = Frame.index(ix, iy);
        const Point2 center = 0.5 * (Frame.cellLower(ix, iy) + Frame.cellUpper(ix, iy));
        // No boundary meets the cell: it is on one side, that of its centre.
        if (crossed[cell] || Frame.cellX(center.x()) != ix || Frame.cellY(center.y()) != iy)
        {
          CellState[cell] = Mixed;
          continue;
        }
        for (int k = CellStart[cell]; k < CellStart[cell + 1]; ++k)
        {
          const Triangle& t = T[CellTriangles[k]];
          if (inTriangle(V[t[0]], V[t[1]], V[t[2]], center))
          {
            CellState[cell] = Inside;
            break;
          }
        }
      }
    }
    InsideRun.assign(Frame.cells(), 0);
    for (int iy = 0; iy < Frame.Ny; ++iy)
    {
      int run = 0;
      for (int ix = Frame.Nx - 1; ix >= 0; --ix)
      {
        const std::size_t cell = Frame.index(ix, iy);
        run = CellState[cell] == Inside ? std::min(run + 1, 255) : 0;
        InsideRun[cell] = static_cast<std::uint8_t>(run);
      }
    }
  }
};

/// Part queries: every cell lists the parts whose box meets it. A part is
/// reported from the first grid cell (in x and y) shared by its box and the
/// query, so no duplicates arise and no scratch state is needed.
struct PartGrid
{
  GridFrame Frame;
  std::vector<int> CellStart;
  std::vector<int> CellParts;
  std::vector<std::array<int, 2>> FirstCell; // per part

  void build(const std::vector<PolygonDomain::ConvexPart>& parts, const Point2& lo, const Point2& hi)
  {
    Frame.setup(lo, hi, std::min<long long>(2 * static_cast<long long>(parts.size()), 1 << 22));
    FirstCell.resize(parts.size());
    CellStart.assign(Frame.cells() + 1, 0);
    for (std::size_t q = 0; q < parts.size(); ++q)
    {
      FirstCell[q] = { Frame.cellX(parts[q].Lower.x()), Frame.cellY(parts[q].Lower.y()) };
      for (int iy = FirstCell[q][1]; iy <= Frame.cellY(parts[q].Upper.y()); ++iy)
      {
        for (int ix = FirstCell[q][0]; ix <= Frame.cellX(parts[q].Upper.x()); ++ix)
        {
          ++CellStart[Frame.index(ix, iy) + 1];
        }
      }
    }
    std::partial_sum(CellStart.begin(), CellStart.end(), CellStart.begin());
    CellParts.resize(CellStart.back());
    std::vector<int> fill(CellStart.begin(), CellStart.end() - 1);
    for (std::size_t q = 0; q < parts.size(); ++q)
    {
      for (int iy = FirstCell[q][1]; iy <= Frame.cellY(parts[q].Upper.y()); ++iy)
      {
        for (int ix = FirstCell[q][0]; ix <= Frame.cellX(parts[q].Upper.x()); ++ix)
        {
          CellParts[fill[Frame.index(ix, iy)]++] = static_cast<int>(q);
        }
      }
    }
  }
};

struct PartIndex
{
  std::vector<PolygonDomain::ConvexPart> Parts;
  PartGrid Grid;
};

} // namespace

// ---------------------------------------------------------------------------

struct PolygonDomain::Impl
{
  std::vector<PolygonLoop> Loops;
  double Area = 0.0;
  Point2 Lower = Point2::Zero(), Upper = Point2::Zero();
  std::vector<Point2> Vertices;
  std::vector<Triangle> Triangles;
  std::vector<Triangle> Neighbors;
  std::vector<VertexSource> Sources;
  std::string RepairReport;
  std::vector<std::array<int, 2>> BoundaryEdges; ///< directed, domain on the left
  PartIndex Merged;
  TriangleGrid Locator;

  // One part per triangle, built on first use (can be large for meshes).
  mutable std::once_flag TrianglePartsBuilt;
  mutable std::unique_ptr<PartIndex> TriangleParts;

  /// Builds everything derived from Vertices, Triangles (CCW) and Loops.
  void finish();
  const PartIndex& parts(bool trianglesOnly) const;
};

void PolygonDomain::Impl::finish()
{
  Neighbors = buildTriangleAdjacency(Vertices, Triangles);
  Area = 0.0;
  bool first = true;
  for (std::size_t t = 0; t < Triangles.size(); ++t)
  {
    const Point2& a = Vertices[Triangles[t][0]];
    const Point2& b = Vertices[Triangles[t][1]];
    const Point2& c = Vertices[Triangles[t][2]];
    Area += 0.5 * cross(b - a, c - a);
    for (const Point2* p : { &a, &b, &c })
    {
      Lower = first ? *p : Lower.cwiseMin(*p);
      Upper = first ? *p : Upper.cwiseMax(*p);
      first = false;
    }
    for (int k = 0; k < 3; ++k)
    {
      if (Neighbors[t][k] < 0)
      {
        BoundaryEdges.push_back({ Triangles[t][k], Triangles[t][(k + 1) % 3] });
      }
    }
  }
  if (!std::isfinite(Area) || !(Area > 0.0) || !Lower.allFinite() || !Upper.allFinite())
  {
    std::ostringstream out;
    out << "the domain area " << Area
        << " is not a positive finite number (coordinates too large or too small)";
    throw InvalidDomainError(out.str());
  }
  Merged.Parts = mergeConvexParts(Vertices, Triangles, Neighbors, MaximumConvexPartVertices);
  Merged.Grid.build(Merged.Parts, Lower, Upper);
  Locator.build(Vertices, Triangles, BoundaryEdges, Lower, Upper);
}

const PartIndex& PolygonDomain::Impl::parts(bool trianglesOnly) const
{
  if (!trianglesOnly)
  {
    return Merged;
  }
  std::call_once(TrianglePartsBuilt, [this]() {
    auto index = std::make_unique<PartIndex>();
    index->Parts = triangleParts(Vertices, Triangles, Neighbors);
    index->Grid.build(index->Parts, Lower, Upper);
    TriangleParts = std::move(index);
  });
  return *TriangleParts;
}

PolygonDomain::PolygonDomain() = default;
PolygonDomain::PolygonDomain(const PolygonDomain&) = default;
// Moves share like copies (the data is immutable), so a moved-from domain
// stays valid.
PolygonDomain::PolygonDomain(PolygonDomain&& other) noexcept : Internals(other.Internals) {}
PolygonDomain& PolygonDomain::operator=(const PolygonDomain&) = default;
PolygonDomain& PolygonDomain::operator=(PolygonDomain&& other) noexcept
{
  Internals = other.Internals;
  return *this;
}
PolygonDomain::~PolygonDomain() = default;


PolygonDomain::PolygonDomain(const std::vector<PolygonLoop>& loops, LoopReading reading)
{
  try
  {
    Internals = buildFromLoops(loops);
  }
  catch (const IntersectingLoopsError& strict)
  {
    if (reading == LoopReading::Strict)
    {
      throw;
    }
    std::string report = std::string("the loops were read as the boundary of their even-odd region (") +
      strict.what() + ")";
    std::shared_ptr<Impl> impl;
    try
    {
      const EvenOddBoundary boundary = evenOddBoundary(loops);
      impl = buildFromLoops(boundary.Loops);
      report += "; vertices added where edges cross: " + std::to_string(boundary.CrossingVertices) +
        ", edges covered an even number of times and left out: " +
        std::to_string(boundary.CancelledEdges);
    }
    catch (const InvalidDomainError& evenOdd)
    {
      throw InvalidDomainError(std::string(strict.what()) +
        "; nor can they be read as the boundary of their even-odd region: " + evenOdd.what());
    }
    // The vertices' sources are the given loops, not the boundary's: the
    // first given vertex at each position; crossing vertices have none.
    std::map<std::pair<double, double>, VertexSource> given;
    for (int l = 0; l < static_cast<int>(loops.size()); ++l)
    {
      for (int k = 0; k < static_cast<int>(loops[l].size()); ++k)
      {
        given.emplace(std::make_pair(loops[l][k].x(), loops[l][k].y()), VertexSource{ l, k });
      }
    }
    for (std::size_t v = 0; v < impl->Vertices.size(); ++v)
    {
      const auto it = given.find(std::make_pair(impl->Vertices[v].x(), impl->Vertices[v].y()));
      impl->Sources[v] = it != given.end() ? it->second : VertexSource{};
    }
    impl->RepairReport = std::move(report);
    Internals = std::move(impl);
  }
}

std::shared_ptr<PolygonDomain::Impl> PolygonDomain::buildFromLoops(const std::vector<PolygonLoop>& loops)
{
  if (loops.empty())
  {
    throw InvalidDomainError("the domain has no loops");
  }
  auto impl = std::make_shared<Impl>();
  IndexedLoops in;
  in.Points = &impl->Vertices;
  std::vector<int> inputLoop;                  // kept loop -> loop given
  std::vector<std::vector<int>> inputVertex;   // kept loop, position -> vertex given
  std::map<std::pair<double, double>, int> at; // position -> vertex index (shared points)
  std::string firstDegenerate;
  for (int l = 0; l < static_cast<int>(loops.size()); ++l)
  {
    const PolygonLoop& loop = loops[l];
    for (int k = 0; k < static_cast<int>(loop.size()); ++k)
    {
      if (!loop[k].allFinite())
      {
        std::ostringstream out;
        out << "loop " << l << " vertex " << k << " has a non-finite coordinate " << formatPoint(loop[k]);
        throw InvalidDomainError(out.str());
      }
    }
    std::vector<int> kept; // positions in `loop`
    for (int k = 0; k < static_cast<int>(loop.size()); ++k)
    {
      if (!kept.empty() && loop[kept.back()] == loop[k])
      {
        continue; // consecutive duplicate
      }
      kept.push_back(k);
    }
    while (kept.size() > 1 && loop[kept.back()] == loop[kept.front()])
    {
      kept.pop_back(); // closing duplicate
    }
    // A loop of fewer than 3 distinct vertices or with all of them on one
    // line encloses no area: it changes the region of odd winding depth
    // nowhere but on a null set, so it is left out (real multipolygons
    // have such rings where a small island collapsed when the coordinates
    // were rounded). Only when every loop is so is the domain refused.
    std::ostringstream degenerate;
    std::vector<std::vector<int>> pieces;
    if (kept.size() < 3)
    {
      degenerate << "loop " << l << " has " << kept.size() << " distinct vertices ("
                 << loop.size() << " given), at least 3 are needed";
    }
    else
    {
      std::size_t j = 2;
      while (j < kept.size() && orient(loop[kept[0]], loop[kept[1]], loop[kept[j]]) == CGAL::COLLINEAR)
      {
        ++j;
      }
      if (j == kept.size())
      {
        degenerate << "loop " << l << " has zero area: all its vertices are collinear";
      }
      else
      {
        removeSpikes(loop, kept);
        if (kept.size() < 3)
        {
          degenerate << "loop " << l << " has zero area: its edges run back along each other";
        }
        else
        {
          pieces = splitAtRepeatedPoints(loop, kept);
          if (pieces.empty())
          {
            degenerate << "loop " << l << " has zero area: it only goes back and forth between its points";
          }
        }
      }
    }
    if (!degenerate.str().empty())
    {
      if (firstDegenerate.empty())
      {
        firstDegenerate = degenerate.str();
      }
      continue;
    }
    // Equal positions become one vertex, so that loops sharing a vertex
    // touch there (validated by triangulateLoops).
    for (std::vector<int>& piece : pieces)
    {
      std::vector<int> indices;
      for (int k : piece)
      {
        const auto [it, added] =
          at.emplace(std::make_pair(loop[k].x(), loop[k].y()), static_cast<int>(impl->Vertices.size()));
        if (added)
        {
          impl->Vertices.push_back(loop[k]);
          impl->Sources.push_back({ l, k });
        }
        indices.push_back(it->second);
      }
      in.Loops.push_back(std::move(indices));
      inputLoop.push_back(l);
      inputVertex.push_back(std::move(piece));
    }
  }
  if (in.Loops.empty())
  {
    throw InvalidDomainError(firstDegenerate);
  }
  // Named as given: a split loop's pieces keep their input loop's number.
  in.NameLoop = [&inputLoop](int l) { return "loop " + std::to_string(inputLoop[l]); };
  in.NameVertex = [&inputLoop, &inputVertex](int l, int k) {
    return "loop " + std::to_string(inputLoop[l]) + " vertex " + std::to_string(inputVertex[l][k]);
  };
  LoopTriangulation lt = triangulateLoops(in);

  for (std::size_t l = 0; l < in.Loops.size(); ++l)
  {
    PolygonLoop loop;
    for (int idx : in.Loops[l])
    {
      loop.push_back(impl->Vertices[idx]);
    }
    // Outer boundaries counter-clockwise, holes clockwise: the domain on the
    // left (first vertex kept).
    if (!lt.DomainOnLeft[l])
    {
      std::reverse(loop.begin() + 1, loop.end());
    }
    impl->Loops.push_back(std::move(loop));
  }
  impl->Triangles = std::move(lt.Triangles);
  impl->finish();
  return impl;
}

PolygonDomain PolygonDomain::fromTriangulation(
  const std::vector<Point2>& points, const std::vector<std::array<int, 3>>& triangles)
{
  if (points.empty() || triangles.empty())
  {
    throw InvalidDomainError("the triangulation is empty (" + std::to_string(points.size()) +
      " points, " + std::to_string(triangles.size()) + " triangles)");
  }
  for (std::size_t k = 0; k < points.size(); ++k)
  {
    if (!points[k].allFinite())
    {
      throw InvalidDomainError(
        "point " + std::to_string(k) + " has a non-finite coordinate " + formatPoint(points[k]));
    }
  }
  auto impl = std::make_shared<Impl>();
  impl->Vertices = points;
  impl->Triangles = triangles;
  const int n = static_cast<int>(points.size());
  double meshArea = 0.0, roundingBound = 0.0;
  for (std::size_t t = 0; t < triangles.size(); ++t)
  {
    Triangle& tri = impl->Triangles[t];
    for (int k = 0; k < 3; ++k)
    {
      if (tri[k] < 0 || tri[k] >= n)
      {
        std::ostringstream out;
        out << "triangle " << t << " refers to point " << tri[k] << ", but there are " << n
            << " points";
        throw InvalidDomainError(out.str());
      }
    }
    const Point2& a = points[tri[0]];
    const Point2& b = points[tri[1]];
    const Point2& c = points[tri[2]];
    const CGAL::Orientation o = orient(a, b, c);
    if (o == CGAL::COLLINEAR)
    {
      std::ostringstream out;
      out << "triangle " << t << " (points " << tri[0] << ", " << tri[1] << ", " << tri[2]
          << ") is degenerate: its corners " << formatPoint(a) << ", " << formatPoint(b) << ", " << formatPoint(c)
          << " are collinear or coincide";
      throw InvalidDomainError(out.str());
    }
    if (o == CGAL::RIGHT_TURN)
    {
      std::swap(tri[1], tri[2]);
    }
    meshArea += 0.5 * std::abs(cross(b - a, c - a));
    roundingBound += (b - a).norm() * (c - a).norm();
  }
  // Boundary: directed edges without a twin; each boundary vertex must have
  // exactly one outgoing boundary edge, else the boundary pinches there.
  std::vector<Triangle> neighbors = buildTriangleAdjacency(impl->Vertices, impl->Triangles);
  std::vector<int> next(points.size(), -1);
  std::vector<int> starts;
  for (std::size_t t = 0; t < triangles.size(); ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      if (neighbors[t][k] >= 0)
      {
        continue;
      }
      const int a = impl->Triangles[t][k], b = impl->Triangles[t][(k + 1) % 3];
      if (next[a] != -1)
      {
        std::ostringstream out;
        out << "the boundary of the triangulation is not simple at point " << a << " "
            << formatPoint(points[a]) << ": several boundary loops or parts of one meet there";
        throw InvalidDomainError(out.str());
      }
      next[a] = b;
      starts.push_back(a);
    }
  }
  IndexedLoops in;
  in.Points = &impl->Vertices;
  std::vector<char> visited(points.size(), 0);
  for (int s : starts)
  {
    if (visited[s])
    {
      continue;
    }
    std::vector<int> loop;
    for (int v = s; !visited[v]; v = next[v])
    {
      visited[v] = 1;
      loop.push_back(v);
    }
    in.Loops.push_back(std::move(loop));
  }
  in.NameLoop = [](int l) { return "boundary loop " + std::to_string(l); };
  in.NameVertex = [&in](int l, int k) {
    return "boundary point " + std::to_string(in.Loops[l][k]);
  };
  LoopTriangulation lt = triangulateLoops(in);
  double enclosedArea = 0.0;
  for (const Triangle& t : lt.Triangles)
  {
    const Point2& a = points[t[0]];
    const Point2& b = points[t[1]];
    const Point2& c = points[t[2]];
    enclosedArea += 0.5 * cross(b - a, c - a);
    roundingBound += (b - a).norm() * (c - a).norm();
  }
  for (std::size_t l = 0; l < in.Loops.size(); ++l)
  {
    if (!lt.DomainOnLeft[l])
    {
      throw InvalidDomainError("the triangles overlap: " + in.NameLoop(static_cast<int>(l)) +
        " runs the wrong way round for a " + (lt.Hole[l] ? "hole" : "outer boundary"));
    }
  }
  // Non-overlapping triangles cover exactly the region their boundary encloses.
  if (std::abs(meshArea - enclosedArea) > 64 * std::numeric_limits<double>::epsilon() * roundingBound)
  {
    std::ostringstream out;
    out.precision(15);
    out << "the triangles overlap: their total area " << meshArea
        << " differs from the area " << enclosedArea << " enclosed by their boundary";
    throw InvalidDomainError(out.str());
  }
  for (const std::vector<int>& loop : in.Loops)
  {
    PolygonLoop l;
    for (int v : loop)
    {
      l.push_back(points[v]);
    }
    impl->Loops.push_back(std::move(l));
  }
  impl->Sources.resize(points.size());
  for (int k = 0; k < n; ++k)
  {
    impl->Sources[k] = { -1, k };
  }
  impl->finish();
  PolygonDomain domain;
  domain.Internals = std::move(impl);
  return domain;
}

const std::string& PolygonDomain::repairReport() const
{
  return Internals->RepairReport;
}

const std::vector<PolygonLoop>& PolygonDomain::loops() const
{
  return Internals->Loops;
}

double PolygonDomain::area() const
{
  return Internals->Area;
}

const Point2& PolygonDomain::lowerCorner() const
{
  return Internals->Lower;
}

const Point2& PolygonDomain::upperCorner() const
{
  return Internals->Upper;
}

bool PolygonDomain::isConvex() const
{
  return Internals->Merged.Parts.size() == 1;
}

const std::vector<Point2>& PolygonDomain::triangulationVertices() const
{
  return Internals->Vertices;
}

const std::vector<std::array<int, 3>>& PolygonDomain::triangles() const
{
  return Internals->Triangles;
}

const std::vector<PolygonDomain::VertexSource>& PolygonDomain::triangulationVertexSources() const
{
  return Internals->Sources;
}

const std::vector<PolygonDomain::ConvexPart>& PolygonDomain::convexParts(bool trianglesOnly) const
{
  return Internals->parts(trianglesOnly).Parts;
}

void PolygonDomain::partsOverlapping(
  const Point2& lo, const Point2& hi, std::vector<int>& result, bool trianglesOnly) const
{
  result.clear();
  const PartIndex& index = Internals->parts(trianglesOnly);
  const std::vector<ConvexPart>& parts = index.Parts;
  auto meets = [&](const ConvexPart& part) {
    return part.Lower.x() <= hi.x() && lo.x() <= part.Upper.x() && part.Lower.y() <= hi.y() &&
      lo.y() <= part.Upper.y();
  };
  if (parts.size() == 1)
  {
    if (meets(parts[0]))
    {
      result.push_back(0);
    }
    return;
  }
  if (!(lo.x() <= Internals->Upper.x() && Internals->Lower.x() <= hi.x() &&
        lo.y() <= Internals->Upper.y() && Internals->Lower.y() <= hi.y()))
  {
    return;
  }
  const PartGrid& grid = index.Grid;
  const int x0 = grid.Frame.cellX(lo.x()), x1 = grid.Frame.cellX(hi.x());
  const int y0 = grid.Frame.cellY(lo.y()), y1 = grid.Frame.cellY(hi.y());
  for (int iy = y0; iy <= y1; ++iy)
  {
    for (int ix = x0; ix <= x1; ++ix)
    {
      const std::size_t cell = grid.Frame.index(ix, iy);
      for (int k = grid.CellStart[cell]; k < grid.CellStart[cell + 1]; ++k)
      {
        const int q = grid.CellParts[k];
        if (std::max(grid.FirstCell[q][0], x0) == ix && std::max(grid.FirstCell[q][1], y0) == iy &&
          meets(parts[q]))
        {
          result.push_back(q);
        }
      }
    }
  }
  std::sort(result.begin(), result.end());
}

bool PolygonDomain::contains(const Point2& p) const
{
  const Impl& d = *Internals;
  if (!(p.x() >= d.Lower.x() && p.x() <= d.Upper.x() && p.y() >= d.Lower.y() &&
        p.y() <= d.Upper.y()))
  {
    return false;
  }
  const TriangleGrid& g = d.Locator;
  const std::size_t cell = g.Frame.index(g.Frame.cellX(p.x()), g.Frame.cellY(p.y()));
  switch (g.CellState[cell])
  {
    case TriangleGrid::Inside:
      return true;
    case TriangleGrid::Outside:
      return false;
    default:
      break;
  }
  for (int k = g.CellStart[cell]; k < g.CellStart[cell + 1]; ++k)
  {
    const Triangle& t = d.Triangles[g.CellTriangles[k]];
    if (inTriangle(d.Vertices[t[0]], d.Vertices[t[1]], d.Vertices[t[2]], p))
    {
      return true;
    }
  }
  return false;
}

bool PolygonDomain::containsBox(const Point2& lo, const Point2& hi) const
{
  const Impl& d = *Internals;
  if (!(lo.x() >= d.Lower.x() && hi.x() <= d.Upper.x() && lo.y() >= d.Lower.y() &&
        hi.y() <= d.Upper.y() && lo.x() <= hi.x() && lo.y() <= hi.y()))
  {
    return false;
  }
  // Every point of the box maps into this range of grid cells; cells known
  // to be entirely inside cover it, row by row.
  const TriangleGrid& g = d.Locator;
  const int x0 = g.Frame.cellX(lo.x()), x1 = g.Frame.cellX(hi.x());
  const int y0 = g.Frame.cellY(lo.y()), y1 = g.Frame.cellY(hi.y());
  const int width = x1 - x0 + 1;
  if (width > 255 || y1 - y0 >= 256)
  {
    return false;
  }
  for (int iy = y0; iy <= y1; ++iy)
  {
    if (g.InsideRun[g.Frame.index(x0, iy)] < width)
    {
      return false;
    }
  }
  return true;
}

int PolygonDomain::locateTriangle(const Point2& p, int hint) const
{
  const Impl& d = *Internals;
  if (!(p.x() >= d.Lower.x() && p.x() <= d.Upper.x() && p.y() >= d.Lower.y() &&
        p.y() <= d.Upper.y()))
  {
    return -1;
  }
  // Visibility walk from the hint, a few steps; the grid is the fallback
  // (the walk may leave a non-convex domain or, rarely, cycle).
  if (hint >= 0 && hint < static_cast<int>(d.Triangles.size()))
  {
    int t = hint;
    for (int step = 0; step < 16 && t >= 0; ++step)
    {
      const Triangle& tri = d.Triangles[t];
      int exit = -1;
      for (int j = 0; j < 3; ++j)
      {
        const int k = (j + step) % 3; // rotating start avoids cycles
        if (orient(d.Vertices[tri[k]], d.Vertices[tri[(k + 1) % 3]], p) == CGAL::RIGHT_TURN)
        {
          exit = k;
          break;
        }
      }
      if (exit < 0)
      {
        return t;
      }
      t = d.Neighbors[t][exit];
    }
  }
  const TriangleGrid& g = d.Locator;
  const std::size_t cell = g.Frame.index(g.Frame.cellX(p.x()), g.Frame.cellY(p.y()));
  if (g.CellState[cell] == TriangleGrid::Outside)
  {
    return -1;
  }
  for (int k = g.CellStart[cell]; k < g.CellStart[cell + 1]; ++k)
  {
    const int t = g.CellTriangles[k];
    const Triangle& tri = d.Triangles[t];
    if (inTriangle(d.Vertices[tri[0]], d.Vertices[tri[1]], d.Vertices[tri[2]], p))
    {
      return t;
    }
  }
  return -1;
}

Point2 PolygonDomain::closestPoint(const Point2& p) const
{
  if (contains(p))
  {
    return p;
  }
  const Impl& d = *Internals;
  double best = std::numeric_limits<double>::infinity();
  Point2 nearest = d.Vertices[d.BoundaryEdges.front()[0]];
  int bestEdge = 0;
  for (std::size_t e = 0; e < d.BoundaryEdges.size(); ++e)
  {
    const Point2& a = d.Vertices[d.BoundaryEdges[e][0]];
    const Point2& b = d.Vertices[d.BoundaryEdges[e][1]];
    const Point2 ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const Point2 q = t == 1.0 ? b : Point2(a + t * ab);
    const double dist = (p - q).squaredNorm();
    if (dist < best)
    {
      best = dist;
      nearest = q;
      bestEdge = static_cast<int>(e);
    }
  }
  if (contains(nearest))
  {
    return nearest;
  }
  // Rounding put the projection just outside: step inward (the domain is on
  // the left of its boundary edges) until it is in, else take a vertex.
  const Point2& a = d.Vertices[d.BoundaryEdges[bestEdge][0]];
  const Point2& b = d.Vertices[d.BoundaryEdges[bestEdge][1]];
  const Point2 inward = Point2(a.y() - b.y(), b.x() - a.x()).normalized();
  double step = std::numeric_limits<double>::epsilon() *
    std::max({ std::abs(nearest.x()), std::abs(nearest.y()), (b - a).norm() });
  for (int k = 0; k < 40; ++k, step *= 2)
  {
    const Point2 q = nearest + step * inward;
    if (contains(q))
    {
      return q;
    }
  }
  return (p - a).squaredNorm() <= (p - b).squaredNorm() ? a : b;
}

void PolygonDomain::wallsNear(const Point2& p, double radius, std::vector<NearbyWall>& walls) const
{
  walls.clear();
  const Impl& d = *Internals;
  const TriangleGrid& g = d.Locator;
  const int x0 = g.Frame.cellX(p.x() - radius), x1 = g.Frame.cellX(p.x() + radius);
  const int y0 = g.Frame.cellY(p.y() - radius), y1 = g.Frame.cellY(p.y() + radius);
  const double squaredRadius = radius * radius;
  for (int iy = y0; iy <= y1; ++iy)
  {
    for (int ix = x0; ix <= x1; ++ix)
    {
      const std::size_t cell = g.Frame.index(ix, iy);
      if (g.CellState[cell] != TriangleGrid::Mixed)
      {
        continue; // no boundary edge crosses a cell wholly inside or outside
      }
      for (int k = g.CellStart[cell]; k < g.CellStart[cell + 1]; ++k)
      {
        const int t = g.CellTriangles[k];
        for (int e = 0; e < 3; ++e)
        {
          if (d.Neighbors[t][e] >= 0)
          {
            continue;
          }
          const Point2& a = d.Vertices[d.Triangles[t][e]];
          const Point2& b = d.Vertices[d.Triangles[t][(e + 1) % 3]];
          const Point2 ab = b - a;
          const double s = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
          const double squaredDistance = (p - (a + s * ab)).squaredNorm();
          if (squaredDistance > squaredRadius)
          {
            continue;
          }
          // Triangles are counter-clockwise: the domain is on the left of
          // a -> b, the outward normal on the right.
          const Point2 outward = Point2(ab.y(), -ab.x()).normalized();
          const double distance = std::sqrt(squaredDistance);
          auto same = std::find_if(walls.begin(), walls.end(),
            [&](const NearbyWall& w) { return (w.OutwardNormal - outward).squaredNorm() < 1e-24; });
          if (same == walls.end())
          {
            walls.push_back({ outward, distance });
          }
          else
          {
            same->Distance = std::min(same->Distance, distance);
          }
        }
      }
    }
  }
}

} // namespace cvt
