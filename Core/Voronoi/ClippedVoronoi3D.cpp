#include "Voronoi/ClippedVoronoi3D.h"

#include "Common/Errors.h"
#include "Common/SiteChecks.h"
#include "Integration/TetrahedronIntegrals.h"
#include "Voronoi/ConvexCell.h"
#include "Voronoi/SiteGrid3D.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace cvt
{
namespace
{

struct Candidate
{
  double D2; // |x_j - x_i|^2
  int Slot;  // the grid slot of j
};

// A block's or ring's candidates in rough distance order: a counting sort into bins
// of d2 (a comparison sort mispredicts a branch per element or so, which
// cost more than the sort's instructions), exact for few candidates. Bin 0
// holds d2 = 0 alone: a coincident site comes first.
class CandidateOrder
{
public:
  /// Empties the list, for at most `sites` candidates.
  void clear(int sites)
  {
    Count = 0;
    if (static_cast<int>(D2s.size()) < sites + 8) // NearSites writes up to eight at a time
    {
      D2s.resize(sites + 8);
      Slots.resize(sites + 8);
      Output.resize(sites + 8);
      BinOf.resize(sites + 8);
    }
  }

  /// Notes the slots [begin, end), for gather().
  void addRange(int begin, int end) { Ranges.push_back({ begin, end }); }

  /// Adds the noted slots k but `self` whose points p_k have |p_k - x|^2 <
  /// limit2 (the NearSites kernel, once for all rows), and forgets them.
  void gather(const SitePoints& points, const double x[3], double limit2, int self)
  {
    Count = ActiveCellKernels.NearSites(points, Ranges.data(), static_cast<int>(Ranges.size()), x,
      limit2, self, D2s.data(), Slots.data(), Count);
    Ranges.clear();
  }

  /// Orders them; then any candidate after one with distance d2 is at
  /// least d2 - slack().
  void order()
  {
    if (Count <= 12)
    {
      for (int a = 0; a < Count; ++a) // insertion sort: stable, exact
      {
        const Candidate c = { D2s[a], Slots[a] };
        int b = a;
        for (; b > 0 && Output[b - 1].D2 > c.D2; --b)
        {
          Output[b] = Output[b - 1];
        }
        Output[b] = c;
      }
      Slack = 0.0;
      return;
    }
    double largest = 0.0;
    for (int c = 0; c < Count; ++c)
    {
      largest = std::max(largest, D2s[c]);
    }
    const double scale = (Bins - 1) / (largest * (1.0 + 1e-12) + 1e-300);
    Slack = 1.0 / scale;
    Start.fill(0);
    for (int c = 0; c < Count; ++c)
    {
      const double d2 = D2s[c];
      const int bin = (d2 > 0.0) + std::min(static_cast<int>(d2 * scale), Bins - 2);
      BinOf[c] = static_cast<unsigned char>(bin);
      ++Start[bin + 1];
    }
    for (int b = 0; b < Bins; ++b)
    {
      Start[b + 1] += Start[b];
    }
    for (int c = 0; c < Count; ++c)
    {
      Output[Start[BinOf[c]]++] = { D2s[c], Slots[c] };
    }
  }

  int size() const { return Count; }
  const Candidate& operator[](int c) const { return Output[c]; }
  double slack() const { return Slack; }

private:
  static constexpr int Bins = 64;
  std::vector<SlotRange> Ranges; // noted, not yet gathered
  std::vector<double> D2s;       // as gathered
  std::vector<int> Slots;
  std::vector<Candidate> Output; // in order
  std::vector<unsigned char> BinOf;
  std::array<int, Bins + 1> Start;
  int Count = 0;
  double Slack = 0.0;
};

struct Scratch
{
  ConvexCell Cell;
  CandidateOrder Candidates;
  long long Clips = 0, Tests = 0, Changed = 0;
};

enum class CellOutcome
{
  Done,
  Failed,
  Coincident
};

} // namespace

struct ClippedVoronoi3D::Impl
{
  const PolyhedronDomain& Domain;
  Density Rho;
  SiteGrid3D Grid;
  tbb::enumerable_thread_specific<Scratch> Scratches;
  std::vector<int> Coincident; // per site: a site at the same place, or -1
  std::vector<std::uint64_t> FaceHashes; // per site, of the last compute()
  Statistics Stats;
  double Scale = 1.0; // the domain's diameter
  // Planes closer than this to a vertex (relative to the cell's size, or to
  // the domain's for its faces) do not cut it: far above the rounding of
  // the vertices, far below any length the integrals see.
  static constexpr double Snap = 1e-12;

  std::vector<Eigen::Vector4d> Planes; // the domain's face planes, unit normals: n . x <= h

  Impl(const PolyhedronDomain& domain, const Density& density) : Domain(domain), Rho(density)
  {
    if (!domain.isConvex())
    {
      throw InvalidDomainError("ClippedVoronoi3D needs a convex domain");
    }
    if (density.kind() == Density::Kind::PiecewiseLinear)
    {
      throw InvalidDensityError("ClippedVoronoi3D takes a constant density or a function");
    }
    Scale = (domain.upperCorner() - domain.lowerCorner()).norm();
    for (const auto& plane : domain.facePlanes())
    {
      const double length = plane.Normal.norm();
      Planes.emplace_back(plane.Normal.x() / length, plane.Normal.y() / length,
        plane.Normal.z() / length, plane.Offset / length);
    }
  }

  // Cuts the cell of the site in grid slot `self` (relative to the site)
  // by the bisectors of its neighbours, nearest first, and by the domain's
  // face planes within its reach, until no other site can reach it.
  // `other` receives a coincident site.
  CellOutcome clipCell(int self, Scratch& s, int& other) const
  {
    const Eigen::Vector3d xi = Grid.slotPoint(self);
    ConvexCell& cell = s.Cell;
    cell.setBox(Domain.lowerCorner() - xi, Domain.upperCorner() - xi, -1);
    // The squared radius; after a clip, stale (an upper bound: the cell
    // only shrinks, so every test against it stays sound) until the next
    // batch test gives it, or it is needed exactly.
    double radius2 = cell.squaredRadius();
    bool stale = false;
    const auto refreshRadius = [&]()
    {
      if (stale)
      {
        radius2 = cell.squaredRadius();
        stale = false;
      }
    };
    // Cuts the cell; false when that ends the cell (emptied: Done; failed).
    CellOutcome outcome = CellOutcome::Done;
    const auto cut = [&](const Eigen::Vector3d& normal, double offset, int label, double snap)
    {
      switch (cell.clip(normal, offset, label, snap))
      {
        case ConvexCell::ClipResult::Unchanged:
          return true;
        case ConvexCell::ClipResult::Clipped:
          ++s.Clips;
          stale = true;
          return true;
        case ConvexCell::ClipResult::Empty:
          return false;
        case ConvexCell::ClipResult::Failed:
          break;
      }
      outcome = CellOutcome::Failed;
      return false;
    };
    const std::array<int, 3> home = Grid.cellOf(xi);
    // Block and rings (the grid's rough distance order), the candidates of
    // each nearest first: the near bisectors shrink the cell early, and
    // sites beyond twice its radius are not even kept.
    auto& candidates = s.Candidates;
    const SitePoints points = Grid.slotPoints();
    const double x[3] = { xi.x(), xi.y(), xi.z() };
    const auto noteRow = [&](int begin, int end) { candidates.addRange(begin, end); };
    // The block of Chebyshev distance 1 (the nearest sites, mostly), then
    // ring after ring.
    for (int r = 1;; ++r)
    {
      refreshRadius();
      candidates.clear(r == 1 ? Grid.mostInBlock(1) : Grid.mostInRing(r));
      bool more = true;
      if (r == 1)
      {
        Grid.forEachInBlock(home, 1, noteRow);
      }
      else
      {
        more = Grid.forEachInRing(home, r, noteRow);
      }
      // Only sites within twice the radius: it only shrinks, the others never cut.
      candidates.gather(points, x, 4.0 * radius2, self);
      candidates.order();
      // Four at a time, tested against the cell in one pass over its
      // vertices: most bisectors cut nothing, and one that misses the cell
      // misses every cell clipped from it. Those that hit are clipped in
      // order (each clip tests again, against the cell as it is by then).
      // A batch is the next four whatever their distance (one beyond twice
      // the radius only misses): which to take is then no branch.
      for (int c = 0; c < candidates.size(); c += 4)
      {
        if (candidates[c].D2 - candidates.slack() >= 4.0 * radius2)
        {
          break; // this and all after it lie beyond twice the radius
        }
        const int count = std::min(4, candidates.size() - c);
        double batch[4][5];
        for (int b = 0; b < 4; ++b)
        {
          const auto [d2, k] = candidates[c + std::min(b, count - 1)];
          const Eigen::Vector3d d = Grid.slotPoint(k) - xi;
          batch[b][0] = d.x();
          batch[b][1] = d.y();
          batch[b][2] = d.z();
          batch[b][3] = 0.5 * d2;
          batch[b][4] = Snap * d2;
          if (d2 == 0.0)
          {
            other = Grid.slotSite(k);
            return CellOutcome::Coincident;
          }
        }
        s.Tests += count;
        const int beyond = cell.planesBeyond(batch, radius2);
        stale = false;
        for (int b = 0; b < count; ++b)
        {
          if ((beyond >> b & 1) != 0 &&
            !cut(Eigen::Vector3d(batch[b][0], batch[b][1], batch[b][2]), batch[b][3],
              Grid.slotSite(candidates[c + b].Slot), batch[b][4]))
          {
            return outcome;
          }
        }
      }
      // The domain's faces within the cell's reach, once the nearest sites
      // have made it small (before them, a boundary cell reaches the box's
      // corners and every face; after, interior cells reach none). Once is
      // enough: the radius only shrinks, so a face out of reach now never
      // cuts.
      refreshRadius();
      if (r == 1)
      {
        for (const Eigen::Vector4d& plane : Planes)
        {
          const double distance = plane[3] - plane.head<3>().dot(xi);
          if ((distance < 0.0 || distance * distance < radius2) &&
            !cut(plane.head<3>(), distance, -1, Snap * Scale))
          {
            return outcome;
          }
        }
      }
      refreshRadius();
      const double bound = Grid.certifiedDistance(xi, home, r);
      if (!more || 4.0 * radius2 <= bound * bound)
      {
        break;
      }
    }
    return CellOutcome::Done;
  }

  // The moments of the clipped cell about x_i (its vertices are relative
  // to x_i already).
  CellMoments integrate(const Eigen::Vector3d& xi, ConvexCell& cell) const
  {
    CellMoments m;
    if (cell.empty())
    {
      return m;
    }
    if (Rho.kind() == Density::Kind::Constant)
    {
      // The cone from the site, in closed form (addConstantDensityTetrahedron
      // with one corner at the origin).
      const double rho = Rho.constantValue();
      const ConeMoments cone = cell.coneMoments();
      m.Mass = rho * cone.Volume6 / 6.0;
      m.FirstMoment = (rho / 24.0) * Eigen::Vector3d(cone.First24[0], cone.First24[1], cone.First24[2]);
      m.SecondMoment = (rho / 120.0) * cone.Second120;
      return m;
    }
    // A density function: the degree-5 rule over the fan of positive
    // tetrahedra from the vertex mean.
    const Eigen::Vector3d mean = cell.vertexMean() + xi;
    cell.forEachFanTriangle(
      [&](int, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c)
      {
        const Eigen::Vector3d tet[4] = { mean, a + xi, b + xi, c + xi };
        addFunctionDensityTetrahedron(tet, xi, Rho, Rho.subdivisions(), m);
      });
    return m;
  }
};

ClippedVoronoi3D::ClippedVoronoi3D(const PolyhedronDomain& domain, const Density& density)
  : Internals(std::make_unique<Impl>(domain, density))
{
}

ClippedVoronoi3D::~ClippedVoronoi3D() = default;

const ClippedVoronoi3D::Statistics& ClippedVoronoi3D::statistics() const
{
  return Internals->Stats;
}

bool ClippedVoronoi3D::compute(const Eigen::VectorXd& sites, Eigen::VectorXd& masses,
  Eigen::VectorXd& firstMoments, Eigen::VectorXd& energies)
{
  Impl& d = *Internals;
  checkSpaceSites(sites);
  const int n = static_cast<int>(sites.size() / 3);
  ++d.Stats.Evaluations;
  d.Grid.build(sites);
  masses.resize(n);
  firstMoments.resize(3 * n);
  energies.resize(n);
  std::vector<int>& coincident = d.Coincident;
  coincident.assign(n, -1);
  std::atomic<bool> failed{ false };
  for (Scratch& s : d.Scratches)
  {
    s.Clips = s.Tests = s.Changed = 0;
  }
  const bool compare = static_cast<int>(d.FaceHashes.size()) == n;
  d.FaceHashes.resize(n);
  const std::vector<int>& order = d.Grid.slotOrder();
  const auto cells = [&](int begin, int end)
  {
    Scratch& s = d.Scratches.local();
    for (int k = begin; k < end && !failed.load(std::memory_order_relaxed); ++k)
    {
      const int i = d.Grid.slotSite(order[k]);
      int other = -1;
      const CellOutcome outcome = d.clipCell(order[k], s, other);
      if (outcome == CellOutcome::Failed)
      {
        failed = true;
        return;
      }
      if (outcome == CellOutcome::Coincident)
      {
        coincident[i] = other;
        continue;
      }
      const std::uint64_t hash = s.Cell.faceHash();
      s.Changed += !compare || hash != d.FaceHashes[i];
      d.FaceHashes[i] = hash;
      const CellMoments m = d.integrate(sites.segment<3>(3 * i), s.Cell);
      masses[i] = m.Mass;
      firstMoments.segment<3>(3 * i) = m.FirstMoment;
      energies[i] = m.SecondMoment;
    }
  };
  if (d.Rho.kind() == Density::Kind::Function && !d.Rho.threadSafe())
  {
    cells(0, n);
  }
  else
  {
    tbb::parallel_for(tbb::blocked_range<int>(0, n, 16),
      [&](const tbb::blocked_range<int>& r) { cells(r.begin(), r.end()); });
  }
  for (int i = 0; i < n; ++i)
  {
    if (coincident[i] >= 0)
    {
      throw InvalidSitesError("sites " + std::to_string(std::min(i, coincident[i])) + " and " +
        std::to_string(std::max(i, coincident[i])) + " coincide");
    }
  }
  d.Stats.Clips = d.Stats.Tests = d.Stats.ChangedCells = 0;
  for (const Scratch& s : d.Scratches)
  {
    d.Stats.Clips += s.Clips;
    d.Stats.Tests += s.Tests;
    d.Stats.ChangedCells += s.Changed;
  }
  if (failed)
  {
    ++d.Stats.Failures;
    return false;
  }
  return true;
}

} // namespace cvt
