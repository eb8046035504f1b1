#include "Voronoi/RestrictedVoronoi2D.h"

#include "Common/Errors.h"
#include "Common/HugePageAllocator.h"
#include "Delaunay/Delaunay2D.h"
#include "Integration/QuadratureRules.h"
#include "Integration/TriangleIntegrals.h"
#include "Voronoi/LabeledPolygon2D.h"
#include "Voronoi/MergeCellPieces2D.h"

#include <Eigen/LU>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace cvt
{

namespace
{
// rho restricted to one convex part: constant, affine (piecewise-linear
// density on a domain triangle) or a general function.
struct PartDensity
{
  Density::Kind Kind = Density::Kind::Constant;
  double Value = 1.0;                                // constant, or affine offset
  Eigen::Vector2d Gradient = Eigen::Vector2d::Zero(); // affine slope

  double at(const Eigen::Vector2d& x) const { return Value + Gradient.dot(x); }
};

// Affine interpolant of the values (ra, rb, rc) at (a, b, c).
PartDensity affineDensity(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
  const Eigen::Vector2d& c, double ra, double rb, double rc)
{
  Eigen::Matrix2d m;
  m << b.x() - a.x(), b.y() - a.y(), c.x() - a.x(), c.y() - a.y();
  const Eigen::Vector2d g = m.inverse() * Eigen::Vector2d(rb - ra, rc - ra);
  PartDensity d;
  d.Kind = Density::Kind::PiecewiseLinear;
  d.Gradient = g;
  d.Value = ra - g.dot(a);
  return d;
}

// A disk inside a convex part (centre: vertex average; radius: its distance
// to the nearest edge line, shrunk by a relative margin for rounding).
struct InscribedDisk
{
  Eigen::Vector2d Centre;
  double SquaredRadius;
};

InscribedDisk inscribedDisk(const std::vector<Eigen::Vector2d>& polygon)
{
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& v : polygon)
  {
    centre += v;
  }
  centre /= static_cast<double>(polygon.size());
  double radius = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < polygon.size(); ++k)
  {
    const Eigen::Vector2d& a = polygon[k];
    const Eigen::Vector2d e = polygon[(k + 1) % polygon.size()] - a;
    const double distance = (e.x() * (centre.y() - a.y()) - e.y() * (centre.x() - a.x())) / e.norm();
    radius = std::min(radius, distance);
  }
  radius *= 1.0 - 1e-9;
  return { centre, radius > 0.0 ? radius * radius : 0.0 };
}

// 2x2 Hessian block accumulated against neighbour Site.
struct NeighbourBlock
{
  int Site;
  Eigen::Matrix2d Block;
};

// Per-thread working storage; one per TBB chunk, so nothing allocates per cell.
struct Scratch
{
  std::vector<Eigen::Vector2d> CellVertices;
  std::vector<int> CellNeighbours;
  std::vector<int> Candidates;
  LabeledPolygon2D Piece, ClipBuffer;
  std::vector<double> Side;
  std::vector<NeighbourBlock> Blocks;
};

// The per-cell Hessian blocks of one compute(), in one flat buffer: site i's
// blocks B_ij (sorted by j) at [i * Stride, i * Stride + Count[i]), or, for
// the rare site with more than Stride facets, in Overflow[i]. One buffer
// sized once (in huge pages, Common/HugePageAllocator.h) instead of a vector
// per site: those were reallocated whenever a site gained a neighbour, from
// the heaps of several threads, and their first touch cost about as many
// page faults per refresh as a P-L-BFGS run saves evaluations.
struct HessianBlocks
{
  static constexpr int Stride = 12; // facets per cell kept in place (typical: 5-7)
  HugePageVector<NeighbourBlock> Slots;
  std::vector<int> Count;
  std::vector<std::vector<NeighbourBlock>> Overflow;
  std::vector<Eigen::Matrix2d> Diagonals;

  void resize(int n)
  {
    Slots.resize(static_cast<std::size_t>(n) * Stride);
    Count.resize(static_cast<std::size_t>(n));
    Overflow.resize(static_cast<std::size_t>(n));
    Diagonals.resize(static_cast<std::size_t>(n));
  }
  int sites() const { return static_cast<int>(Count.size()); }
  // Stores site i's blocks (sorted by site).
  void set(int i, const std::vector<NeighbourBlock>& blocks)
  {
    const std::size_t count = blocks.size();
    Count[static_cast<std::size_t>(i)] = static_cast<int>(count);
    if (count <= static_cast<std::size_t>(Stride))
    {
      std::copy(blocks.begin(), blocks.end(), Slots.begin() + static_cast<std::ptrdiff_t>(i) * Stride);
      Overflow[static_cast<std::size_t>(i)].clear();
    }
    else
    {
      Overflow[static_cast<std::size_t>(i)].assign(blocks.begin(), blocks.end());
    }
  }
  const NeighbourBlock* begin(int i) const
  {
    return Count[static_cast<std::size_t>(i)] <= Stride
      ? Slots.data() + static_cast<std::ptrdiff_t>(i) * Stride
      : Overflow[static_cast<std::size_t>(i)].data();
  }
  const NeighbourBlock* end(int i) const { return begin(i) + Count[static_cast<std::size_t>(i)]; }
  const Eigen::Matrix2d* find(int i, int j) const
  {
    const NeighbourBlock* const last = end(i);
    const NeighbourBlock* const it = std::lower_bound(
      begin(i), last, j, [](const NeighbourBlock& nb, int site) { return nb.Site < site; });
    return it != last && it->Site == j ? &it->Block : nullptr;
  }
};

// The sparse Hessian from the per-cell blocks: B_ij (i != j) is the facet
// integral that cell i computed against neighbour j, D_i the diagonal
// block. Both sides of a facet integrate the same segment, so
// H_ij = (B_ij + B_ji^T) / 2 averages their rounding and makes H exactly
// symmetric (a facet seen from one side only, a rounding sliver, counts
// half). Built directly in compressed column form — column block j holds
// the rows of {j} ∪ N(j) in increasing order — with no triplet sort: O(nnz),
// the columns filled in parallel. h keeps its storage, with headroom: the
// pattern grows and shrinks by a few flips between calls, and an exact-size
// reallocation would copy and first-touch it again.
void assembleHessian(const HessianBlocks& rows, std::vector<std::vector<int>>& extras,
  std::vector<int>& outer, Eigen::SparseMatrix<double>& h)
{
  const int n = rows.sites();
  // Sites i that list j without being listed by j (rare): extra rows of column j.
  extras.resize(n);
  for (auto& e : extras)
  {
    e.clear();
  }
  for (int i = 0; i < n; ++i)
  {
    for (const NeighbourBlock* nb = rows.begin(i); nb != rows.end(i); ++nb)
    {
      if (!rows.find(nb->Site, i))
      {
        extras[nb->Site].push_back(i);
      }
    }
  }
  outer.assign(2 * n + 1, 0);
  for (int j = 0; j < n; ++j)
  {
    const int count = 2 * static_cast<int>(rows.Count[j] + 1 + extras[j].size());
    outer[2 * j + 1] = outer[2 * j] + count;
    outer[2 * j + 2] = outer[2 * j + 1] + count;
  }
  h.resize(2 * n, 2 * n); // keeps the entries' storage
  if (h.data().allocatedSize() < outer[2 * n])
  {
    h.reserve(outer[2 * n] + outer[2 * n] / 8);
  }
  h.resizeNonZeros(outer[2 * n]);
  std::copy(outer.begin(), outer.end(), h.outerIndexPtr());
  int* inner = h.innerIndexPtr();
  double* values = h.valuePtr();

  const auto fillColumns = [&](const tbb::blocked_range<int>& range) {
    std::vector<int> sites;
    for (int j = range.begin(); j != range.end(); ++j)
    {
      sites.clear();
      sites.push_back(j);
      for (const NeighbourBlock* nb = rows.begin(j); nb != rows.end(j); ++nb)
      {
        sites.push_back(nb->Site);
      }
      sites.insert(sites.end(), extras[j].begin(), extras[j].end());
      std::sort(sites.begin(), sites.end());
      int k0 = outer[2 * j], k1 = outer[2 * j + 1];
      for (int i : sites)
      {
        Eigen::Matrix2d block;
        if (i == j)
        {
          block = 0.5 * (rows.Diagonals[j] + rows.Diagonals[j].transpose());
        }
        else
        {
          block.setZero();
          if (const Eigen::Matrix2d* bij = rows.find(i, j))
          {
            block += *bij;
          }
          if (const Eigen::Matrix2d* bji = rows.find(j, i))
          {
            block += bji->transpose();
          }
          block *= 0.5;
        }
        for (int u = 0; u < 2; ++u)
        {
          inner[k0] = 2 * i + u;
          values[k0++] = block(u, 0);
          inner[k1] = 2 * i + u;
          values[k1++] = block(u, 1);
        }
      }
    }
  };
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 256), fillColumns);
}
} // namespace

struct RestrictedVoronoi2D::Impl
{
  const PolygonDomain Domain; // copies share the domain's data
  const Density Rho;
  bool TrianglesOnly;                    // parts are single triangles (PL density)
  std::vector<PartDensity> PartDensities;
  std::vector<std::vector<int>> PartEdgeLabels; // per part edge: boundary or diagonal label
  std::vector<InscribedDisk> PartDisks;

  Delaunay2D Delaunay;
  Eigen::VectorXd Sites, Masses, Centroids, Energies;
  double TotalEnergy = 0.0;
  Eigen::SparseMatrix<double> Hessian;
  // Hessian assembly storage, kept between calls (no allocation storms).
  HessianBlocks HessianRows;
  std::vector<std::vector<int>> HessianExtras;
  std::vector<int> HessianOuter;

  Impl(const PolygonDomain& domain, const Density& density);
  const std::vector<PolygonDomain::ConvexPart>& parts() const
  {
    return Domain.convexParts(TrianglesOnly);
  }

  // Clips the Voronoi cell of site i (already in s.CellVertices/Neighbours)
  // with part p into s.Piece; false when the piece is empty.
  bool clipCellWithPart(int p, Scratch& s) const;
  // Integrates the piece in s.Piece for site x with the density of part p.
  void integratePiece(int p, const Eigen::Vector2d& x, const LabeledPolygon2D& piece,
    CellMoments2D& moments) const;
  // Adds the facet integrals of the piece's bisector edges (paper §4.3).
  void accumulateFacets(int i, int p, const LabeledPolygon2D& piece, Scratch& s,
    Eigen::Matrix2d& diagonal) const;
  // Visits every non-empty piece of cell i: visit(part, piece).
  template <typename Visit>
  void forEachPiece(int i, Scratch& s, Visit&& visit) const;
};

RestrictedVoronoi2D::Impl::Impl(const PolygonDomain& domain, const Density& density)
  : Domain(domain)
  , Rho(density)
  , TrianglesOnly(density.kind() == Density::Kind::PiecewiseLinear)
{
  const auto& vertices = domain.triangulationVertices();
  const auto& triangles = domain.triangles();
  density.checkVertexCount(vertices.size());
  const auto& convex = parts();
  PartDensities.resize(convex.size());
  for (std::size_t p = 0; p < convex.size(); ++p)
  {
    PartDensity& d = PartDensities[p];
    d.Kind = density.kind();
    d.Value = density.kind() == Density::Kind::Constant ? density.constantValue() : 0.0;
    if (density.kind() == Density::Kind::PiecewiseLinear)
    {
      const auto& t = triangles[convex[p].Triangles.front()];
      const auto& values = density.vertexValues();
      d = affineDensity(vertices[t[0]], vertices[t[1]], vertices[t[2]], values[t[0]],
        values[t[1]], values[t[2]]);
    }
  }

  // Clip labels of the part edges: the domain boundary, or the diagonal
  // shared with the neighbouring part (same id on both sides, so output
  // pieces can be glued back across it).
  PartEdgeLabels.resize(convex.size());
  PartDisks.resize(convex.size());
  for (std::size_t p = 0; p < convex.size(); ++p)
  {
    const auto& part = convex[p];
    PartDisks[p] = inscribedDisk(part.Vertices);
    PartEdgeLabels[p].resize(part.Vertices.size());
    for (std::size_t k = 0; k < part.Vertices.size(); ++k)
    {
      PartEdgeLabels[p][k] =
        part.Diagonal[k] < 0 ? EdgeLabel::DomainBoundary : EdgeLabel::diagonal(part.Diagonal[k]);
    }
  }
}

bool RestrictedVoronoi2D::Impl::clipCellWithPart(int p, Scratch& s) const
{
  const auto& part = parts()[p];
  LabeledPolygon2D& piece = s.Piece;
  piece.Vertices.assign(s.CellVertices.begin(), s.CellVertices.end());
  // Most cells lie well inside a part: a disk inscribed in the part proves
  // it without testing every edge.
  const InscribedDisk& disk = PartDisks[p];
  bool insideDisk = true;
  for (const Eigen::Vector2d& v : piece.Vertices)
  {
    insideDisk = insideDisk && (v - disk.Centre).squaredNorm() < disk.SquaredRadius;
  }
  piece.Labels.assign(s.CellNeighbours.begin(), s.CellNeighbours.end());
  for (int& label : piece.Labels)
  {
    label = label < 0 ? EdgeLabel::Frame : label;
  }
  const std::size_t m = insideDisk ? 0 : part.Vertices.size();
  for (std::size_t k = 0; k < m && piece.size() >= 3; ++k)
  {
    clipByHalfPlane(piece, part.Vertices[k], part.Vertices[(k + 1) % m],
      PartEdgeLabels[p][k], s.ClipBuffer, s.Side);
  }
  return piece.size() >= 3;
}

void RestrictedVoronoi2D::Impl::integratePiece(int p, const Eigen::Vector2d& x,
  const LabeledPolygon2D& piece, CellMoments2D& moments) const
{
  const PartDensity& d = PartDensities[p];
  const auto& v = piece.Vertices;
  const std::size_t m = v.size();
  switch (d.Kind)
  {
    case Density::Kind::Constant:
      for (std::size_t k = 1; k + 1 < m; ++k)
      {
        integrateTriangleConstant(v[0], v[k], v[k + 1], x, d.Value, moments);
      }
      break;
    case Density::Kind::PiecewiseLinear:
    {
      const double r0 = d.at(v[0]);
      for (std::size_t k = 1; k + 1 < m; ++k)
      {
        integrateTriangleLinear(
          v[0], v[k], v[k + 1], r0, d.at(v[k]), d.at(v[k + 1]), x, moments);
      }
      break;
    }
    case Density::Kind::Function:
      for (std::size_t k = 1; k + 1 < m; ++k)
      {
        integrateTriangleQuadrature(v[0], v[k], v[k + 1], x, Rho, moments);
      }
      break;
  }
}

void RestrictedVoronoi2D::Impl::accumulateFacets(int i, int p, const LabeledPolygon2D& piece,
  Scratch& s, Eigen::Matrix2d& diagonal) const
{
  // On the facet Omega_i ∩ Omega_j, with d = |x_j - x_i| (paper §4.3):
  //   d2F/dx_i dx_j  =  \int 2 rho/d (x_i - x)(x_j - x)^T,
  //   d2F/dx_i^2    -=  \int 2 rho/d (x_i - x)(x_i - x)^T.
  // The integrands are quadratic times rho: 3-point Gauss is exact for
  // constant and linear rho.
  const Eigen::Vector2d xi(Sites[2 * i], Sites[2 * i + 1]);
  const PartDensity& d = PartDensities[p];
  const std::size_t m = piece.size();
  for (std::size_t k = 0; k < m; ++k)
  {
    const int j = piece.Labels[k];
    if (j < 0)
    {
      continue;
    }
    const Eigen::Vector2d& a = piece.Vertices[k];
    const Eigen::Vector2d& b = piece.Vertices[(k + 1) % m];
    const double length = (b - a).norm();
    if (length == 0.0)
    {
      continue;
    }
    const Eigen::Vector2d xj(Sites[2 * j], Sites[2 * j + 1]);
    // A density function is integrated on 2^s sub-segments, matching the
    // 4^s sub-triangles of the cell integrals.
    const int segments = d.Kind == Density::Kind::Function ? 1 << Rho.subdivisions() : 1;
    const double scale = 2.0 * length / ((xj - xi).norm() * segments);
    Eigen::Matrix2d offDiagonal = Eigen::Matrix2d::Zero();
    for (int piece = 0; piece < segments; ++piece)
    {
      for (const SegmentQuadraturePoint& q : segmentQuadrature3())
      {
        const Eigen::Vector2d x = a + ((piece + q.T) / segments) * (b - a);
        const double rho = d.Kind == Density::Kind::Function
          ? Rho.evaluate(Eigen::Vector3d(x.x(), x.y(), 0.0))
          : d.at(x);
        const double w = scale * q.Weight * rho;
        const Eigen::Vector2d ui = xi - x, uj = xj - x;
        offDiagonal.noalias() += w * ui * uj.transpose();
        diagonal.noalias() -= w * ui * ui.transpose();
      }
    }
    auto block = std::find_if(
      s.Blocks.begin(), s.Blocks.end(), [j](const NeighbourBlock& nb) { return nb.Site == j; });
    if (block == s.Blocks.end())
    {
      s.Blocks.push_back({ j, offDiagonal });
    }
    else
    {
      block->Block += offDiagonal;
    }
  }
}

template <typename Visit>
void RestrictedVoronoi2D::Impl::forEachPiece(int i, Scratch& s, Visit&& visit) const
{
  Delaunay.voronoiCell(i, s.CellVertices, s.CellNeighbours);
  Eigen::Vector2d lo = s.CellVertices[0], hi = s.CellVertices[0];
  for (const Eigen::Vector2d& v : s.CellVertices)
  {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  // A cell in grid cells known to be inside the domain is one piece, not
  // clipped: in a non-convex domain it would otherwise be clipped by every
  // convex part its box meets (a polygon with many vertices, such as a
  // coastline, has thousands of long thin parts). Not for a piecewise-linear
  // density, whose parts are triangles of their own affine density.
  if (!TrianglesOnly && Domain.containsBox(lo, hi))
  {
    s.Piece.Vertices.assign(s.CellVertices.begin(), s.CellVertices.end());
    s.Piece.Labels.assign(s.CellNeighbours.begin(), s.CellNeighbours.end());
    for (int& label : s.Piece.Labels)
    {
      label = label < 0 ? EdgeLabel::Frame : label;
    }
    visit(0, s.Piece); // every part has the same density here
    return;
  }
  Domain.partsOverlapping(lo, hi, s.Candidates, TrianglesOnly);
  for (int p : s.Candidates)
  {
    if (clipCellWithPart(p, s))
    {
      visit(p, s.Piece);
    }
  }
}

RestrictedVoronoi2D::RestrictedVoronoi2D(const PolygonDomain& domain, const Density& density)
  : Internals(std::make_unique<Impl>(domain, density))
{
}

RestrictedVoronoi2D::~RestrictedVoronoi2D() = default;

void RestrictedVoronoi2D::compute(const Eigen::VectorXd& sites, bool withHessian)
{
  computeInto(sites, withHessian ? &Internals->Hessian : nullptr);
}

void RestrictedVoronoi2D::compute(const Eigen::VectorXd& sites, Eigen::SparseMatrix<double>& hessian)
{
  // The diagram's own matrix is not filled: hessian() stays empty.
  Internals->Hessian.resize(0, 0);
  computeInto(sites, &hessian);
}

void RestrictedVoronoi2D::computeInto(const Eigen::VectorXd& sites, Eigen::SparseMatrix<double>* hessian)
{
  Impl& d = *Internals;
  const bool withHessian = hessian != nullptr;
  const int n = static_cast<int>(sites.size() / 2);
  if (n < 1)
  {
    throw InvalidSitesError("the restricted Voronoi diagram needs at least one site");
  }
  d.Sites = sites;
  d.Delaunay.update(sites, d.Domain.lowerCorner(), d.Domain.upperCorner());
  d.Masses.resize(n);
  d.Centroids.resize(2 * n);
  d.Energies.resize(n);

  HessianBlocks& rows = d.HessianRows;
  if (withHessian)
  {
    rows.resize(n);
  }

  const std::vector<int>& order = d.Delaunay.spatialOrder();
  auto processRange = [&](const tbb::blocked_range<int>& range) {
    Scratch s;
    for (int k = range.begin(); k != range.end(); ++k)
    {
      const int i = order[k];
      const Eigen::Vector2d x(sites[2 * i], sites[2 * i + 1]);
      CellMoments2D moments;
      Eigen::Matrix2d diagonal = Eigen::Matrix2d::Zero();
      s.Blocks.clear();
      d.forEachPiece(i, s, [&](int p, const LabeledPolygon2D& piece) {
        d.integratePiece(p, x, piece, moments);
        if (withHessian)
        {
          d.accumulateFacets(i, p, piece, s, diagonal);
        }
      });
      d.Masses[i] = moments.Mass;
      d.Energies[i] = moments.Energy;
      const Eigen::Vector2d c = moments.Mass > 0.0 ? Eigen::Vector2d(moments.Moment / moments.Mass) : x;
      d.Centroids[2 * i] = c.x();
      d.Centroids[2 * i + 1] = c.y();
      if (withHessian)
      {
        rows.Diagonals[i] = diagonal + 2.0 * moments.Mass * Eigen::Matrix2d::Identity();
        std::sort(s.Blocks.begin(), s.Blocks.end(),
          [](const NeighbourBlock& a, const NeighbourBlock& b) { return a.Site < b.Site; });
        rows.set(i, s.Blocks);
      }
    }
  };
  if (d.Rho.threadSafe())
  {
    tbb::parallel_for(tbb::blocked_range<int>(0, n, 64), processRange);
  }
  else
  {
    processRange(tbb::blocked_range<int>(0, n));
  }

  d.TotalEnergy = 0.0;
  for (int i = 0; i < n; ++i)
  {
    d.TotalEnergy += d.Energies[i];
  }
  if (!std::isfinite(d.TotalEnergy))
  {
    throw NumericalError("the CVT energy is not finite");
  }

  if (withHessian)
  {
    assembleHessian(rows, d.HessianExtras, d.HessianOuter, *hessian);
  }
}

Eigen::Index RestrictedVoronoi2D::numberOfSites() const
{
  return Internals->Masses.size();
}

double RestrictedVoronoi2D::energy() const
{
  return Internals->TotalEnergy;
}

const Eigen::VectorXd& RestrictedVoronoi2D::masses() const
{
  return Internals->Masses;
}

const Eigen::VectorXd& RestrictedVoronoi2D::centroids() const
{
  return Internals->Centroids;
}

const Eigen::VectorXd& RestrictedVoronoi2D::energies() const
{
  return Internals->Energies;
}

void RestrictedVoronoi2D::gradient(Eigen::VectorXd& g) const
{
  const Impl& d = *Internals;
  const Eigen::Index n = d.Masses.size();
  g.resize(2 * n);
  for (Eigen::Index i = 0; i < n; ++i)
  {
    g[2 * i] = 2.0 * d.Masses[i] * (d.Sites[2 * i] - d.Centroids[2 * i]);
    g[2 * i + 1] = 2.0 * d.Masses[i] * (d.Sites[2 * i + 1] - d.Centroids[2 * i + 1]);
  }
}

const Eigen::SparseMatrix<double>& RestrictedVoronoi2D::hessian() const
{
  return Internals->Hessian;
}

std::vector<std::vector<int>> RestrictedVoronoi2D::neighbors() const
{
  const int n = Internals->Delaunay.numberOfSites();
  std::vector<std::vector<int>> result(n);
  for (int i = 0; i < n; ++i)
  {
    result[i] = Internals->Delaunay.neighbors(i);
  }
  return result;
}

RestrictedVoronoi2D::Statistics RestrictedVoronoi2D::statistics() const
{
  const Delaunay2D::Statistics& s = Internals->Delaunay.statistics();
  Statistics result;
  result.Rebuilds = s.Rebuilds;
  result.Repairs = s.Repairs;
  result.Flips = s.Flips;
  result.Relocations = s.Relocations;
  return result;
}

std::vector<RestrictedVoronoi2D::CellPiece> RestrictedVoronoi2D::cellPieces() const
{
  const Impl& d = *Internals;
  const int n = static_cast<int>(d.Masses.size());
  const double tolerance =
    1e-9 * (d.Domain.upperCorner() - d.Domain.lowerCorner()).lpNorm<Eigen::Infinity>();
  std::vector<std::vector<CellPiece>> perSite(n);
  auto processRange = [&](const tbb::blocked_range<int>& range) {
    Scratch s;
    std::vector<CellPiece2D> pieces;
    for (int i = range.begin(); i != range.end(); ++i)
    {
      const Eigen::Vector2d x(d.Sites[2 * i], d.Sites[2 * i + 1]);
      pieces.clear();
      d.forEachPiece(i, s, [&](int p, const LabeledPolygon2D& piece) {
        CellPiece2D out;
        out.Polygon = piece;
        d.integratePiece(p, x, piece, out.Moments);
        pieces.push_back(std::move(out));
      });
      mergeCellPieces(pieces, tolerance);
      for (const CellPiece2D& piece : pieces)
      {
        CellPiece out;
        out.Site = i;
        out.Vertices = piece.Polygon.Vertices;
        out.Mass = piece.Moments.Mass;
        out.Energy = piece.Moments.Energy;
        out.Centroid = piece.Moments.Mass > 0.0 ? Point2(piece.Moments.Moment / piece.Moments.Mass)
                                                : Point2(x);
        perSite[i].push_back(std::move(out));
      }
    }
  };
  if (d.Rho.threadSafe())
  {
    tbb::parallel_for(tbb::blocked_range<int>(0, n, 64), processRange);
  }
  else
  {
    processRange(tbb::blocked_range<int>(0, n));
  }
  std::vector<CellPiece> result;
  for (auto& site : perSite)
  {
    for (auto& piece : site)
    {
      result.push_back(std::move(piece));
    }
  }
  return result;
}

} // namespace cvt
