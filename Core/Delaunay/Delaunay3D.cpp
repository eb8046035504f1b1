#include "Delaunay/Delaunay3D.h"

#include "Common/Errors.h"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <climits>
#include <cstdint>
#include <sstream>

namespace cvt
{
namespace
{

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_3<int, Kernel>;
using CellBase = CGAL::Triangulation_cell_base_with_info_3<int, Kernel,
  CGAL::Delaunay_triangulation_cell_base_3<Kernel>>;
using DataStructure = CGAL::Triangulation_data_structure_3<VertexBase, CellBase>;
using Triangulation = CGAL::Delaunay_triangulation_3<Kernel, DataStructure>;
using CPoint = Kernel::Point_3;
using VertexHandle = Triangulation::Vertex_handle;
using CellHandle = Triangulation::Cell_handle;

CPoint site(const Eigen::VectorXd& sites, Eigen::Index i)
{
  return CPoint(sites[3 * i], sites[3 * i + 1], sites[3 * i + 2]);
}

[[noreturn]] void coincident(int a, int b)
{
  std::ostringstream msg;
  msg << "sites " << std::min(a, b) << " and " << std::max(a, b) << " coincide";
  throw InvalidSitesError(msg.str());
}

} // namespace

struct Delaunay3D::Impl
{
  Triangulation T;
  std::vector<VertexHandle> Vertices;  // by site
  std::vector<CellHandle> Cells;       // finite cells first; index = info
  int FiniteCells = 0;
  std::vector<std::array<int, 4>> CellSites; // finite cells, canonical
  // Flat copy of the combinatorics (all cells; site -1 is the infinite
  // vertex) and the facet tests of the Delaunay check, so that the check
  // and the ring export run over arrays instead of CGAL handles.
  std::vector<std::array<int, 4>> CellVertices, CellNeighbors;
  std::vector<std::array<int, 2>> SphereTests;  // (finite cell, opposite site)
  std::vector<std::array<int, 4>> HullTests;    // (a, b, c, d): d not outside plane abc
  Eigen::VectorXd Sites;
  bool Valid = false;
  bool FlatIsCurrent = false; // the flat arrays describe T (no change since flatten())

  void build(const Eigen::VectorXd& sites)
  {
    Valid = false;
    FlatIsCurrent = false;
    const Eigen::Index n = sites.size() / 3;
    std::vector<std::pair<CPoint, int>> points;
    points.reserve(n);
    for (Eigen::Index i = 0; i < n; ++i)
    {
      points.emplace_back(site(sites, i), static_cast<int>(i));
    }
    T.clear();
    T.insert(points.begin(), points.end()); // spatial sort inside
    Vertices.assign(n, VertexHandle());
    for (VertexHandle v : T.finite_vertex_handles())
    {
      Vertices[v->info()] = v;
    }
    if (static_cast<Eigen::Index>(T.number_of_vertices()) < n)
    {
      for (Eigen::Index j = 0; j < n; ++j)
      {
        if (Vertices[j] == VertexHandle())
        {
          const VertexHandle other = T.nearest_vertex(site(sites, j));
          T.clear();
          coincident(other->info(), static_cast<int>(j));
        }
      }
    }
    Sites = sites;
    Valid = true;
  }

  void setPoints(const Eigen::VectorXd& sites)
  {
    for (std::size_t i = 0; i < Vertices.size(); ++i)
    {
      Vertices[i]->set_point(site(sites, static_cast<Eigen::Index>(i)));
    }
  }

  // Numbers the cells — finite ones canonically (sorted by their sorted
  // sites: CGAL's container order can depend on memory addresses after
  // vertex removals), infinite ones after them — and copies the
  // combinatorics into flat arrays with the facet tests.
  void flatten()
  {
    Cells.clear();
    // Canonical order by counting sort on the smallest site, then a short
    // insertion sort of each bucket (about 6 cells per site) by the rest.
    struct Key
    {
      std::array<int, 4> Sorted;
      CellHandle Cell;
    };
    std::vector<Key> keys;
    keys.reserve(T.number_of_finite_cells());
    const int n = static_cast<int>(Vertices.size());
    std::vector<int> bucket(n + 1, 0);
    for (CellHandle c : T.finite_cell_handles())
    {
      std::array<int, 4> v = { c->vertex(0)->info(), c->vertex(1)->info(), c->vertex(2)->info(),
        c->vertex(3)->info() };
      std::sort(v.begin(), v.end());
      keys.push_back({ v, c });
      ++bucket[v[0] + 1];
    }
    for (int i = 0; i < n; ++i)
    {
      bucket[i + 1] += bucket[i];
    }
    std::vector<Key> ordered(keys.size());
    {
      std::vector<int> fill(bucket.begin(), bucket.end() - 1);
      for (const Key& k : keys)
      {
        ordered[fill[k.Sorted[0]]++] = k;
      }
    }
    for (int i = 0; i < n; ++i)
    {
      std::sort(ordered.begin() + bucket[i], ordered.begin() + bucket[i + 1],
        [](const Key& x, const Key& y) { return x.Sorted < y.Sorted; });
    }
    for (const Key& k : ordered)
    {
      k.Cell->info() = static_cast<int>(Cells.size());
      Cells.push_back(k.Cell);
    }
    FiniteCells = static_cast<int>(Cells.size());
    FlatIsCurrent = true;
    for (CellHandle c : T.all_cell_handles())
    {
      if (T.is_infinite(c))
      {
        c->info() = static_cast<int>(Cells.size());
        Cells.push_back(c);
      }
    }
    const int count = static_cast<int>(Cells.size());
    CellVertices.resize(count);
    CellNeighbors.resize(count);
    CellSites.resize(FiniteCells);
    for (int c = 0; c < count; ++c)
    {
      for (int k = 0; k < 4; ++k)
      {
        const VertexHandle v = Cells[c]->vertex(k);
        CellVertices[c][k] = T.is_infinite(v) ? -1 : v->info();
        CellNeighbors[c][k] = Cells[c]->neighbor(k)->info();
      }
      if (c < FiniteCells)
      {
        // Smallest site first by an even permutation (keeps the orientation).
        static constexpr int even[4][4] = { { 0, 1, 2, 3 }, { 1, 0, 3, 2 }, { 2, 3, 0, 1 },
          { 3, 2, 1, 0 } };
        const auto& v = CellVertices[c];
        const int m = static_cast<int>(std::min_element(v.begin(), v.end()) - v.begin());
        CellSites[c] = { v[even[m][0]], v[even[m][1]], v[even[m][2]], v[even[m][3]] };
      }
    }
    SphereTests.clear();
    HullTests.clear();
    // The finite facet of an infinite cell, as DT3::side_of_sphere orders it.
    static constexpr int hullFacet[4][3] = { { 2, 1, 3 }, { 2, 3, 0 }, { 1, 0, 3 }, { 0, 1, 2 } };
    for (int c = 0; c < count; ++c)
    {
      const bool finite = c < FiniteCells;
      for (int i = 0; i < 4; ++i)
      {
        const int n = CellNeighbors[c][i];
        // Each facet once; finite-infinite pairs are covered by the
        // orientation of the finite cell.
        if (n < c || (n < FiniteCells) != finite)
        {
          continue;
        }
        int j = 0;
        while (CellNeighbors[n][j] != c)
        {
          ++j;
        }
        const int opposite = CellVertices[n][j];
        if (finite)
        {
          SphereTests.push_back({ c, opposite });
        }
        else
        {
          const auto& v = CellVertices[c];
          const int k = static_cast<int>(std::find(v.begin(), v.end(), -1) - v.begin());
          HullTests.push_back(
            { v[hullFacet[k][0]], v[hullFacet[k][1]], v[hullFacet[k][2]], opposite });
        }
      }
    }
  }

  // The exact Delaunay check of the flat combinatorics at `sites`. For each
  // failing cell or facet, the site that moved farthest since `previous` is
  // returned (re-inserting it is the likeliest repair).
  std::vector<int> failingSites(const Eigen::VectorXd& sites, const Eigen::VectorXd& previous) const
  {
    // The tests are independent: run them in parallel chunks, each with its
    // own list; the merged list is sorted, so the result does not depend on
    // the scheduling.
    const std::size_t cells = static_cast<std::size_t>(FiniteCells);
    const std::size_t total = cells + SphereTests.size() + HullTests.size();
    tbb::enumerable_thread_specific<std::vector<int>> lists;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, total, 8192),
      [&](const tbb::blocked_range<std::size_t>& range)
      {
        std::vector<int>& failing = lists.local();
        const auto point = [&](int s) { return site(sites, s); };
        const auto blame = [&](const int* v, int count)
        {
          int worst = -1;
          double largest = -1.0;
          for (int k = 0; k < count; ++k)
          {
            if (v[k] < 0)
            {
              continue;
            }
            const double d =
              (sites.segment<3>(3 * v[k]) - previous.segment<3>(3 * v[k])).squaredNorm();
            if (d > largest)
            {
              largest = d;
              worst = v[k];
            }
          }
          failing.push_back(worst);
        };
        for (std::size_t k = range.begin(); k < range.end(); ++k)
        {
          if (k < cells)
          {
            const auto& v = CellVertices[k];
            if (CGAL::orientation(point(v[0]), point(v[1]), point(v[2]), point(v[3])) !=
              CGAL::POSITIVE)
            {
              blame(v.data(), 4);
            }
          }
          else if (k < cells + SphereTests.size())
          {
            const auto& t = SphereTests[k - cells];
            const auto& v = CellVertices[t[0]];
            // For a positively oriented cell the positive side is the inside.
            if (CGAL::side_of_oriented_sphere(point(v[0]), point(v[1]), point(v[2]),
                  point(v[3]), point(t[1])) == CGAL::ON_POSITIVE_SIDE)
            {
              const int five[5] = { v[0], v[1], v[2], v[3], t[1] };
              blame(five, 5);
            }
          }
          else
          {
            const auto& t = HullTests[k - cells - SphereTests.size()];
            const CPoint a = point(t[0]), b = point(t[1]), c = point(t[2]), d = point(t[3]);
            const CGAL::Orientation o = CGAL::orientation(a, b, c, d);
            if (o == CGAL::POSITIVE ||
              (o == CGAL::COPLANAR &&
                CGAL::coplanar_side_of_bounded_circle(a, b, c, d) == CGAL::ON_BOUNDED_SIDE))
            {
              blame(t.data(), 4);
            }
          }
        }
      });
    std::vector<int> failing;
    for (const auto& list : lists)
    {
      failing.insert(failing.end(), list.begin(), list.end());
    }
    std::sort(failing.begin(), failing.end());
    failing.erase(std::unique(failing.begin(), failing.end()), failing.end());
    return failing;
  }

  // The same exact tests, on the CGAL triangulation itself, for the cells
  // incident to the `region` sites only (their orientation, and each of
  // their facets against the neighbour's opposite vertex, hull facets
  // included: side_of_sphere of an infinite cell tests the hull plane).
  // After re-inserting vertices, every cell CGAL made is incident to a moved
  // vertex or to one of its former neighbours (the retriangulated hole), so
  // the region of those covers every test that can have changed.
  std::vector<int> failingNear(const std::vector<int>& region, const Eigen::VectorXd& sites,
    const Eigen::VectorXd& previous) const
  {
    std::vector<CellHandle> cells;
    for (int s : region)
    {
      T.incident_cells(Vertices[s], std::back_inserter(cells));
    }
    std::sort(cells.begin(), cells.end());
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
    std::vector<int> failing;
    const auto blame = [&](const VertexHandle* v, int count)
    {
      int worst = -1;
      double largest = -1.0;
      for (int k = 0; k < count; ++k)
      {
        if (T.is_infinite(v[k]))
        {
          continue;
        }
        const int s = v[k]->info();
        const double d = (sites.segment<3>(3 * s) - previous.segment<3>(3 * s)).squaredNorm();
        if (d > largest)
        {
          largest = d;
          worst = s;
        }
      }
      failing.push_back(worst);
    };
    for (CellHandle c : cells)
    {
      const VertexHandle v[4] = { c->vertex(0), c->vertex(1), c->vertex(2), c->vertex(3) };
      const bool finite = !T.is_infinite(c);
      if (finite &&
        CGAL::orientation(v[0]->point(), v[1]->point(), v[2]->point(), v[3]->point()) !=
          CGAL::POSITIVE)
      {
        blame(v, 4);
        continue;
      }
      for (int i = 0; i < 4; ++i)
      {
        const CellHandle n = c->neighbor(i);
        const VertexHandle opposite = n->vertex(n->index(c));
        if ((!finite && T.is_infinite(n)) || T.is_infinite(opposite))
        {
          continue; // two infinite cells; or the finite side tests this facet
        }
        if (T.side_of_sphere(c, opposite->point()) == CGAL::ON_BOUNDED_SIDE)
        {
          const VertexHandle five[5] = { v[0], v[1], v[2], v[3], opposite };
          blame(five, 5);
        }
      }
    }
    std::sort(failing.begin(), failing.end());
    failing.erase(std::unique(failing.begin(), failing.end()), failing.end());
    return failing;
  }
};

Delaunay3D::Delaunay3D() : Internals(std::make_unique<Impl>()) {}
Delaunay3D::~Delaunay3D() = default;

void Delaunay3D::reset()
{
  Internals->Valid = false;
  Internals->T.clear();
}

Eigen::Index Delaunay3D::numberOfSites() const
{
  return Internals->Valid ? static_cast<Eigen::Index>(Internals->Vertices.size()) : 0;
}

int Delaunay3D::dimension() const
{
  return Internals->Valid ? Internals->T.dimension() : -1;
}

const std::vector<std::array<int, 4>>& Delaunay3D::cells() const
{
  return Internals->CellSites;
}

bool Delaunay3D::isValid() const
{
  return Internals->Valid && Internals->T.is_valid(false);
}

Delaunay3D::Update Delaunay3D::update(const Eigen::VectorXd& sites)
{
  if (sites.size() % 3 != 0 || sites.size() == 0)
  {
    throw InvalidSitesError("site coordinates must come in (x, y, z) triples, got " +
      std::to_string(sites.size()) + " values");
  }
  const Eigen::Index n = sites.size() / 3;
  for (Eigen::Index i = 0; i < n; ++i)
  {
    if (!sites.segment<3>(3 * i).allFinite())
    {
      throw InvalidSitesError("site " + std::to_string(i) + " has a non-finite coordinate");
    }
  }
  Impl& d = *Internals;
  const auto rebuild = [&]()
  {
    d.build(sites);
    ++Stats.Builds;
    exportTopology();
    return Update::Built;
  };
  if (!d.Valid || static_cast<Eigen::Index>(d.Vertices.size()) != n || d.T.dimension() < 3)
  {
    return rebuild();
  }

  const Eigen::VectorXd previous = d.Sites;
  d.setPoints(sites);
  std::vector<int> failing = d.failingSites(sites, previous);
  if (failing.empty())
  {
    d.Sites = sites;
    ++Stats.Kept;
    return Update::Kept;
  }

  // Repair: from a triangulation that is Delaunay for `valid` positions,
  // re-insert the failing vertices at their new places (CGAL move keeps the
  // vertex and its site index), then try the others at theirs. Each round
  // re-checks only around the moved vertices (failingNear); their moves can
  // break tests nearby, but the count shrinks geometrically (for 10^5
  // slightly moved sites: 264, 140, 79, 43, 21, 1, 0). When nothing is left
  // the whole triangulation is checked once more, as after a kept update.
  const std::size_t limit = std::max<std::size_t>(8, static_cast<std::size_t>(n / 20));
  Eigen::VectorXd valid = previous;
  std::vector<char> moved(n, 0);
  std::vector<int> region, adjacent;
  std::vector<VertexHandle> around;
  try
  {
    for (int round = 0; round < 16 && !failing.empty() && failing.size() <= limit; ++round)
    {
      d.setPoints(valid);
      region.clear();
      for (int s : failing)
      {
        if (moved[s])
        {
          continue;
        }
        const VertexHandle v = d.Vertices[s];
        around.clear();
        d.T.adjacent_vertices(v, std::back_inserter(around));
        for (VertexHandle a : around)
        {
          if (!d.T.is_infinite(a))
          {
            region.push_back(a->info());
          }
        }
        d.FlatIsCurrent = false;
        const VertexHandle r = d.T.move(v, site(sites, s));
        if (r != v)
        {
          d.Valid = false;
          coincident(r->info(), s);
        }
        moved[s] = 1;
        region.push_back(s);
        valid.segment<3>(3 * s) = sites.segment<3>(3 * s);
        ++Stats.Moves;
      }
      if (d.T.dimension() < 3)
      {
        break; // the moves made the sites coplanar: rebuild (failing is not empty)
      }
      d.setPoints(sites);
      std::sort(region.begin(), region.end());
      region.erase(std::unique(region.begin(), region.end()), region.end());
      failing = d.failingNear(region, sites, valid);
      if (failing.empty())
      {
        d.flatten();
        failing = d.failingSites(sites, valid);
      }
      if (std::all_of(failing.begin(), failing.end(), [&](int s) { return moved[s] != 0; }))
      {
        break; // nothing left to re-insert: give up on repairing
      }
    }
  }
  catch (const InvalidSitesError&)
  {
    d.Valid = false;
    throw;
  }
  if (!failing.empty())
  {
    return rebuild();
  }
  d.Sites = sites;
  ++Stats.Repairs;
  exportTopology();
  return Update::Repaired;
}

void Delaunay3D::exportTopology()
{
  Impl& d = *Internals;
  const int n = static_cast<int>(d.Vertices.size());
  EdgeOffsets.assign(n + 1, 0);
  EdgeNeighbors.clear();
  EdgeRings.clear();
  RingOffsets.assign(1, 0);
  RingCells.clear();

  if (d.T.dimension() < 3)
  {
    // Degenerate sites: no cells; every site neighbours every other.
    d.Cells.clear();
    d.CellSites.clear();
    d.CellVertices.clear();
    d.CellNeighbors.clear();
    d.SphereTests.clear();
    d.HullTests.clear();
    d.FiniteCells = 0;
    RingOffsets.push_back(0); // one empty ring shared by all edges
    for (int i = 0; i < n; ++i)
    {
      EdgeOffsets[i + 1] = EdgeOffsets[i] + (n - 1);
      for (int j = 0; j < n; ++j)
      {
        if (j != i)
        {
          EdgeNeighbors.push_back(j);
          EdgeRings.push_back(0);
        }
      }
    }
    return;
  }

  if (!d.FlatIsCurrent)
  {
    d.flatten(); // a repair ends with a check of the flat arrays: then they are current
  }
  const int cellCount = d.FiniteCells;

  // Cells around each site (finite and infinite), for walking the rings.
  std::vector<int> incidenceOffsets(n + 1, 0), incidence;
  for (const auto& v : d.CellVertices)
  {
    for (int s : v)
    {
      if (s >= 0)
      {
        ++incidenceOffsets[s + 1];
      }
    }
  }
  for (int i = 0; i < n; ++i)
  {
    incidenceOffsets[i + 1] += incidenceOffsets[i];
  }
  incidence.resize(incidenceOffsets[n]);
  {
    std::vector<int> fill(incidenceOffsets.begin(), incidenceOffsets.end() - 1);
    for (int c = 0; c < static_cast<int>(d.CellVertices.size()); ++c)
    {
      for (int s : d.CellVertices[c])
      {
        if (s >= 0)
        {
          incidence[fill[s]++] = c;
        }
      }
    }
  }

  // Each edge (u, v), u < v, once, in order of u then v; its ring walked
  // through the flat neighbours, starting at its smallest finite cell and
  // turning towards the smaller neighbour of that cell (infinite cells, -1
  // in the ring, count as the largest) so that it does not depend on CGAL.
  struct EdgeRecord
  {
    int A, B, Ring;
  };
  std::vector<EdgeRecord> records;
  std::vector<std::pair<int, int>> local; // (v, start cell) per u
  std::vector<int> ring;
  const auto position = [&](int c, int s)
  {
    const auto& v = d.CellVertices[c];
    return v[0] == s ? 0 : v[1] == s ? 1 : v[2] == s ? 2 : 3;
  };
  for (int u = 0; u < n; ++u)
  {
    local.clear();
    for (int k = incidenceOffsets[u]; k < incidenceOffsets[u + 1]; ++k)
    {
      const int c = incidence[k];
      for (int v : d.CellVertices[c])
      {
        if (v > u)
        {
          bool known = false;
          for (const auto& l : local)
          {
            known = known || l.first == v;
          }
          if (!known)
          {
            local.emplace_back(v, c);
          }
        }
      }
    }
    std::sort(local.begin(), local.end());
    for (const auto& [v, start] : local)
    {
      // Walk: leave the current cell through the facet opposite w (it holds
      // u, v and z); in the next cell the new vertex w' is opposite the
      // facet we came through; continue with (w, z) = (z, w').
      ring.clear();
      int w = -2, z = -2;
      for (int s : d.CellVertices[start])
      {
        if (s != u && s != v)
        {
          (w == -2 ? w : z) = s;
        }
      }
      int current = start;
      for (int guard = 0; guard < 100000; ++guard)
      {
        ring.push_back(current < cellCount ? current : -1);
        const int next = d.CellNeighbors[current][position(current, w)];
        if (next == start)
        {
          break;
        }
        int fresh = -2;
        for (int s : d.CellVertices[next])
        {
          if (s != u && s != v && s != z)
          {
            fresh = s;
          }
        }
        w = z;
        z = fresh;
        current = next;
      }
      const int m = static_cast<int>(ring.size());
      int first = -1;
      for (int k = 0; k < m; ++k)
      {
        if (ring[k] >= 0 && (first < 0 || ring[k] < ring[first]))
        {
          first = k;
        }
      }
      bool backwards = false;
      if (first >= 0 && m > 2)
      {
        const auto key = [](int c) { return c < 0 ? INT_MAX : c; };
        backwards = key(ring[(first + m - 1) % m]) < key(ring[(first + 1) % m]);
      }
      const int s0 = first < 0 ? 0 : first;
      records.push_back({ u, v, static_cast<int>(RingOffsets.size()) - 1 });
      for (int k = 0; k < m; ++k)
      {
        RingCells.push_back(ring[((backwards ? s0 - k : s0 + k) % m + m) % m]);
      }
      RingOffsets.push_back(static_cast<int>(RingCells.size()));
      ++EdgeOffsets[u + 1];
      ++EdgeOffsets[v + 1];
    }
  }
  for (int i = 0; i < n; ++i)
  {
    EdgeOffsets[i + 1] += EdgeOffsets[i];
  }
  // Records come sorted by (u, v): filling in that order lists each site's
  // lower neighbours (ascending), then its higher ones (ascending).
  EdgeNeighbors.assign(EdgeOffsets[n], -1);
  EdgeRings.assign(EdgeOffsets[n], -1);
  std::vector<int> fill(EdgeOffsets.begin(), EdgeOffsets.end() - 1);
  for (const EdgeRecord& r : records)
  {
    EdgeNeighbors[fill[r.A]] = r.B;
    EdgeRings[fill[r.A]++] = r.Ring;
    EdgeNeighbors[fill[r.B]] = r.A;
    EdgeRings[fill[r.B]++] = r.Ring;
  }
}

} // namespace cvt
