#include "Delaunay/Delaunay3D.h"

#include "Common/Errors.h"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <climits>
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
  std::vector<std::array<int, 4>> CellSites;
  Eigen::VectorXd Sites;
  bool Valid = false;

  void build(const Eigen::VectorXd& sites)
  {
    Valid = false;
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

  // The exact Delaunay check at the current vertex positions. For each
  // failing cell or facet, the vertex that moved farthest since `previous`
  // is returned (re-inserting it is the likeliest repair).
  std::vector<int> failingSites(const Eigen::VectorXd& previous) const
  {
    std::vector<int> failing;
    const auto displacement = [&](VertexHandle v)
    {
      const int s = v->info();
      const CPoint& p = v->point();
      return (Eigen::Vector3d(p.x(), p.y(), p.z()) - previous.segment<3>(3 * s)).squaredNorm();
    };
    const auto blame = [&](CellHandle c, VertexHandle extra)
    {
      VertexHandle worst = extra;
      double largest = extra == VertexHandle() ? -1.0 : displacement(extra);
      for (int k = 0; k < 4; ++k)
      {
        const VertexHandle v = c->vertex(k);
        if (!T.is_infinite(v) && displacement(v) > largest)
        {
          largest = displacement(v);
          worst = v;
        }
      }
      failing.push_back(worst->info());
    };
    for (CellHandle c : Cells)
    {
      const int a = c->info();
      const bool finite = a < FiniteCells;
      if (finite &&
        CGAL::orientation(c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(),
          c->vertex(3)->point()) != CGAL::POSITIVE)
      {
        blame(c, VertexHandle());
        continue;
      }
      for (int i = 0; i < 4; ++i)
      {
        const CellHandle n = c->neighbor(i);
        const int b = n->info();
        // Each facet once; finite-infinite pairs are covered by the
        // orientation of the finite cell.
        if (b < a || (b < FiniteCells) != finite)
        {
          continue;
        }
        const VertexHandle w = n->vertex(n->index(c));
        if (T.side_of_sphere(c, w->point()) == CGAL::ON_BOUNDED_SIDE)
        {
          blame(c, w);
        }
      }
    }
    std::sort(failing.begin(), failing.end());
    failing.erase(std::unique(failing.begin(), failing.end()), failing.end());
    return failing;
  }

  // Numbers the cells (finite first) and lists the finite cells' sites.
  void numberCells()
  {
    Cells.clear();
    CellSites.clear();
    for (CellHandle c : T.finite_cell_handles())
    {
      c->info() = static_cast<int>(Cells.size());
      Cells.push_back(c);
      CellSites.push_back({ c->vertex(0)->info(), c->vertex(1)->info(), c->vertex(2)->info(),
        c->vertex(3)->info() });
    }
    FiniteCells = static_cast<int>(Cells.size());
    for (CellHandle c : T.all_cell_handles())
    {
      if (T.is_infinite(c))
      {
        c->info() = static_cast<int>(Cells.size());
        Cells.push_back(c);
      }
    }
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
  std::vector<int> failing = d.failingSites(previous);
  if (failing.empty())
  {
    d.Sites = sites;
    ++Stats.Kept;
    return Update::Kept;
  }

  // Repair: from a triangulation that is Delaunay for `valid` positions,
  // re-insert the failing vertices at their new places (CGAL move keeps the
  // vertex and its site index), then try the others at theirs.
  const std::size_t limit = std::max<std::size_t>(8, static_cast<std::size_t>(n / 20));
  Eigen::VectorXd valid = previous;
  std::vector<char> moved(n, 0);
  try
  {
    for (int round = 0; round < 4 && !failing.empty() && failing.size() <= limit; ++round)
    {
      d.setPoints(valid);
      for (int s : failing)
      {
        if (moved[s])
        {
          continue;
        }
        const VertexHandle v = d.Vertices[s];
        const VertexHandle r = d.T.move(v, site(sites, s));
        if (r != v)
        {
          d.Valid = false;
          coincident(r->info(), s);
        }
        moved[s] = 1;
        valid.segment<3>(3 * s) = sites.segment<3>(3 * s);
        ++Stats.Moves;
      }
      d.numberCells();
      d.setPoints(sites);
      failing = d.failingSites(valid);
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

  d.numberCells();
  // CGAL's iteration orders depend on memory addresses (handles compare by
  // address), so everything exported is put in a canonical order that
  // depends only on the triangulation: cells sorted by their sorted sites,
  // each cell starting at its smallest site (an even permutation keeps the
  // orientation), edges sorted by neighbour, rings starting at their
  // smallest cell and turning towards the smaller of its two neighbours.
  const int cellCount = d.FiniteCells;
  std::vector<std::array<int, 4>> keys(cellCount);
  for (int c = 0; c < cellCount; ++c)
  {
    keys[c] = d.CellSites[c];
    std::sort(keys[c].begin(), keys[c].end());
  }
  std::vector<int> order(cellCount), rank(cellCount);
  for (int c = 0; c < cellCount; ++c)
  {
    order[c] = c;
  }
  std::sort(order.begin(), order.end(), [&](int a, int b) { return keys[a] < keys[b]; });
  std::vector<std::array<int, 4>> canonical(cellCount);
  for (int r = 0; r < cellCount; ++r)
  {
    rank[order[r]] = r;
    std::array<int, 4> v = d.CellSites[order[r]];
    // Even permutations: rotate the smallest site to the front, keeping
    // the parity with a 3-cycle of the others.
    const int smallest = static_cast<int>(std::min_element(v.begin(), v.end()) - v.begin());
    static constexpr int evenToFront[4][4] = { { 0, 1, 2, 3 }, { 1, 0, 3, 2 }, { 2, 3, 0, 1 },
      { 3, 2, 1, 0 } };
    const std::array<int, 4> w = { v[evenToFront[smallest][0]], v[evenToFront[smallest][1]],
      v[evenToFront[smallest][2]], v[evenToFront[smallest][3]] };
    canonical[r] = w;
  }
  d.CellSites = std::move(canonical);
  std::vector<CellHandle> cellsByRank(d.Cells.size());
  for (int c = 0; c < cellCount; ++c)
  {
    cellsByRank[rank[c]] = d.Cells[c];
    d.Cells[c]->info() = rank[c];
  }
  for (std::size_t c = cellCount; c < d.Cells.size(); ++c)
  {
    cellsByRank[c] = d.Cells[c];
  }
  d.Cells = std::move(cellsByRank);

  // Edges with their rings, then sorted per site by neighbour.
  struct EdgeRecord
  {
    int A, B, Ring;
  };
  std::vector<EdgeRecord> records;
  records.reserve(d.T.number_of_finite_edges());
  std::vector<int> ring;
  for (const auto& e : d.T.finite_edges())
  {
    const int a = e.first->vertex(e.second)->info(), b = e.first->vertex(e.third)->info();
    ring.clear();
    auto circulator = d.T.incident_cells(e), done = circulator;
    do
    {
      const int c = circulator->info();
      ring.push_back(c < cellCount ? c : -1);
    } while (++circulator != done);
    // Canonical start: the smallest finite cell; direction: towards its
    // smaller neighbour (infinite cells count as the largest).
    int start = -1;
    for (std::size_t k = 0; k < ring.size(); ++k)
    {
      if (ring[k] >= 0 && (start < 0 || ring[k] < ring[start]))
      {
        start = static_cast<int>(k);
      }
    }
    const int m = static_cast<int>(ring.size());
    bool backwards = false;
    if (start >= 0 && m > 2)
    {
      const int next = ring[(start + 1) % m], previous = ring[(start + m - 1) % m];
      // Infinite (-1) neighbours compare as larger than any cell.
      const auto key = [](int c) { return c < 0 ? INT_MAX : c; };
      backwards = key(previous) < key(next);
    }
    records.push_back({ a, b, static_cast<int>(RingOffsets.size()) - 1 });
    for (int k = 0; k < m; ++k)
    {
      const int s0 = start < 0 ? 0 : start;
      RingCells.push_back(ring[((backwards ? s0 - k : s0 + k) % m + m) % m]);
    }
    RingOffsets.push_back(static_cast<int>(RingCells.size()));
    ++EdgeOffsets[a + 1];
    ++EdgeOffsets[b + 1];
  }
  for (int i = 0; i < n; ++i)
  {
    EdgeOffsets[i + 1] += EdgeOffsets[i];
  }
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
  std::vector<std::pair<int, int>> local;
  for (int i = 0; i < n; ++i)
  {
    local.clear();
    for (int e = EdgeOffsets[i]; e < EdgeOffsets[i + 1]; ++e)
    {
      local.emplace_back(EdgeNeighbors[e], EdgeRings[e]);
    }
    std::sort(local.begin(), local.end());
    for (int e = EdgeOffsets[i]; e < EdgeOffsets[i + 1]; ++e)
    {
      EdgeNeighbors[e] = local[e - EdgeOffsets[i]].first;
      EdgeRings[e] = local[e - EdgeOffsets[i]].second;
    }
  }
}

} // namespace cvt
