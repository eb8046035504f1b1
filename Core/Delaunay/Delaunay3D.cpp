#include "Delaunay/Delaunay3D.h"

#include "Common/Errors.h"
#include "Common/SiteChecks.h"
#include "Delaunay/CircumsphereFilter.h"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <climits>
#include <numeric>
#include <cstdint>
#include <sstream>

namespace cvt
{
namespace
{

// A cell's number (Delaunay3D::cells()); -1 until numbered, which is how
// the cells CGAL creates in a repair are recognised.
struct CellNumber
{
  int Value = -1;
  unsigned Checked = 0; // stamp of the last failingNear() that tested the cell
};

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_3<int, Kernel>;
using CellBase = CGAL::Triangulation_cell_base_with_info_3<CellNumber, Kernel,
  CGAL::Delaunay_triangulation_cell_base_3<Kernel>>;
using DataStructure = CGAL::Triangulation_data_structure_3<VertexBase, CellBase>;
using Triangulation = CGAL::Delaunay_triangulation_3<Kernel, DataStructure>;
using CPoint = Kernel::Point_3;
using VertexHandle = Triangulation::Vertex_handle;
using CellHandle = Triangulation::Cell_handle;
using Quadruple = std::array<int, 4>;

constexpr Quadruple NoCell = { -1, -1, -1, -1 };

// A cell's sorted site quadruple packed into two 64-bit words (sites are
// non-negative ints), so that the lexicographic order of quadruples, the
// hot comparison of the ring export, is two integer comparisons. Infinite
// cells and unused numbers get the largest key.
struct CellKey
{
  std::uint64_t High, Low;
};
constexpr CellKey LastKey = { ~std::uint64_t(0), ~std::uint64_t(0) };

inline CellKey packed(const Quadruple& q)
{
  const auto word = [](int a, int b)
  { return std::uint64_t(std::uint32_t(a)) << 32 | std::uint32_t(b); };
  return { word(q[0], q[1]), word(q[2], q[3]) };
}

inline bool before(const CellKey& a, const CellKey& b)
{
  return a.High < b.High || (a.High == b.High && a.Low < b.Low);
}

inline bool isFinite(const CellKey& key)
{
  return key.High != LastKey.High;
}

// The sites of a finite cell sorted, then the last two swapped if sorting
// took an odd permutation of CGAL's order: positively oriented, and the
// same for the same cell whatever CGAL's order (so is the circumcentre
// computed from it). A five-comparator sorting network; each exchange is a
// transposition, so their count gives the permutation's parity.
inline Quadruple canonicalSites(Quadruple q, Quadruple& sorted)
{
  bool odd = false;
  const auto order = [&](int i, int j)
  {
    if (q[i] > q[j])
    {
      std::swap(q[i], q[j]);
      odd = !odd;
    }
  };
  order(0, 1);
  order(2, 3);
  order(0, 2);
  order(1, 3);
  order(1, 2);
  sorted = q;
  return odd ? Quadruple{ q[0], q[1], q[3], q[2] } : q;
}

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
  std::vector<VertexHandle> Vertices; // by site
  Eigen::VectorXd Sites;
  bool Valid = false;

  // The cells by number (finite and infinite; site -1 is the infinite
  // vertex), so that the check and the star walks run over arrays instead
  // of CGAL handles. Numbers of deleted cells are free for reuse.
  std::vector<CellHandle> Handles;
  std::vector<Quadruple> CellVertices;  // CGAL's order (positively oriented)
  std::vector<Quadruple> CellNeighbors; // numbers; neighbour k is opposite vertex k
  std::vector<Quadruple> Opposite;      // the neighbour's vertex across facet k
  std::vector<Quadruple> CellSites;     // finite cells: smallest first, same orientation
  std::vector<CellKey> Keys;            // finite cells: sorted sites; else LastKey
  std::vector<char> Alive;
  std::vector<int> FreeNumbers;
  std::vector<std::vector<int>> SiteCells; // numbers of the cells incident to each site
  std::vector<Delaunay3D::SiteStar> Stars;
  std::vector<unsigned> Seen; // stamp per number, for the incremental update
  unsigned Stamp = 0;
  unsigned CheckStamp = 0; // of failingNear()
  // edgesOf(): per site, the call that last listed it; and its list.
  std::vector<unsigned> Listed;
  unsigned ListStamp = 0;
  std::vector<std::pair<int, int>> Edges; // (neighbour, a cell on the edge)
  // exportAll(): the xor of each cell's vertices; the sites in CGAL's
  // order and each one's place in it; per cell in CGAL's order its number
  // (first: its first site's place); where each place's cells start.
  std::vector<int> VertexXors, WalkOrder, SiteRank, CellNumbers, RankBegin;
  // Every edge's ring, once; the edges (u < v; grouped by u) and each
  // u's first; per site the number of edges and of ring cells (then: the
  // edges written).
  struct EdgeRing
  {
    int U, V, Begin; // ring from Begin to the next edge's Begin
  };
  std::vector<int> AllRings, FirstEdge, Degree, RingTotal;
  std::vector<EdgeRing> AllEdges;
  // exportTouched(): scratch.
  std::vector<CellHandle> IncidentScratch;
  std::vector<int> RereadScratch, CandidateScratch, RingScratch;
  std::vector<std::vector<int>> ListScratch;
  // failingSites(): whether each site is blamed.
  std::unique_ptr<std::atomic<unsigned char>[]> Blamed;
  std::size_t BlamedSize = 0;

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

  int siteOf(VertexHandle v) const { return T.is_infinite(v) ? -1 : v->info(); }

  int newNumber(CellHandle c)
  {
    int k;
    if (!FreeNumbers.empty())
    {
      k = FreeNumbers.back();
      FreeNumbers.pop_back();
    }
    else
    {
      k = static_cast<int>(Handles.size());
      Handles.emplace_back();
      CellVertices.emplace_back();
      CellNeighbors.emplace_back();
      Opposite.emplace_back();
      CellSites.emplace_back();
      Keys.emplace_back();
      Alive.emplace_back();
      Seen.emplace_back(0);
    }
    Handles[k] = c;
    Alive[k] = 1;
    c->info().Value = k;
    return k;
  }

  void freeNumber(int k)
  {
    Alive[k] = 0;
    CellSites[k] = NoCell;
    Keys[k] = LastKey;
    FreeNumbers.push_back(k);
  }

  // Copies cell k's combinatorics from CGAL (its neighbours are numbered).
  void record(int k)
  {
    const CellHandle c = Handles[k];
    Quadruple& v = CellVertices[k];
    for (int i = 0; i < 4; ++i)
    {
      v[i] = siteOf(c->vertex(i));
      const CellHandle n = c->neighbor(i);
      CellNeighbors[k][i] = n->info().Value;
      Opposite[k][i] = siteOf(n->vertex(n->index(c)));
    }
    setKey(k);
  }

  // Keys[k] and CellSites[k] from CellVertices[k].
  void setKey(int k)
  {
    const Quadruple& v = CellVertices[k];
    if ((v[0] | v[1] | v[2] | v[3]) < 0)
    {
      CellSites[k] = NoCell;
      Keys[k] = LastKey;
      return;
    }
    Quadruple sorted;
    CellSites[k] = canonicalSites(v, sorted);
    Keys[k] = packed(sorted);
  }

  // Numbers every cell afresh (in CGAL's order) and exports all stars.
  void exportAll()
  {
    const int n = static_cast<int>(Vertices.size());
    FreeNumbers.clear();
    SiteCells.resize(n);
    Stars.resize(n);
    for (int i = 0; i < n; ++i)
    {
      SiteCells[i].clear();
    }
    if (T.dimension() < 3)
    {
      // Degenerate sites: no cells; every site neighbours every other.
      Handles.clear();
      CellVertices.clear();
      CellNeighbors.clear();
      Opposite.clear();
      CellSites.clear();
      Keys.clear();
      Alive.clear();
      Seen.clear();
      for (int i = 0; i < n; ++i)
      {
        Stars[i].Neighbors.clear();
        Stars[i].RingOffsets.assign(1, 0);
        Stars[i].RingCells.clear();
        for (int j = 0; j < n; ++j)
        {
          if (j != i)
          {
            Stars[i].Neighbors.push_back(j);
            Stars[i].RingOffsets.push_back(0);
          }
        }
      }
      return;
    }
    // The sites in CGAL's vertex order, which is the spatially sorted
    // insertion order, and the cells numbered in the order of their first
    // site in it (a counting sort): the star walks below, and the
    // restricted Voronoi diagram after them, read the cells around a site
    // and its neighbours, which then have nearby numbers. In CGAL's cell
    // order they are scattered over arrays larger than the L2 cache, and
    // the walks wait on memory at every cell.
    const int count = static_cast<int>(T.tds().number_of_cells());
    WalkOrder.clear();
    SiteRank.resize(n);
    for (VertexHandle vertex : T.finite_vertex_handles())
    {
      SiteRank[vertex->info()] = static_cast<int>(WalkOrder.size());
      WalkOrder.push_back(vertex->info());
    }
    // Two passes over CGAL's cells in its order, which reads CGAL's memory
    // in sequence: their first site's rank, counted; their numbers. Then
    // one in the numbers' order, where a cell's neighbours were visited
    // shortly before: the sites (and the cells incident to each site) and
    // the neighbours. Last, the neighbour's vertex opposite each facet:
    // the xor of its four vertices with the three shared ones (the
    // infinite vertex, -1, included: xor is its own inverse).
    CellNumbers.resize(count);
    RankBegin.assign(n + 1, 0);
    int j = 0;
    for (CellHandle c : T.all_cell_handles())
    {
      int rank = n - 1; // every cell has three finite vertices at least
      for (int i = 0; i < 4; ++i)
      {
        const VertexHandle v = c->vertex(i);
        if (!T.is_infinite(v))
        {
          rank = std::min(rank, SiteRank[v->info()]);
        }
      }
      CellNumbers[j++] = rank;
      ++RankBegin[rank + 1];
    }
    std::partial_sum(RankBegin.begin(), RankBegin.end(), RankBegin.begin());
    Handles.resize(count);
    j = 0;
    for (CellHandle c : T.all_cell_handles())
    {
      const int k = RankBegin[CellNumbers[j++]]++;
      c->info().Value = k;
      Handles[k] = c;
    }
    CellVertices.resize(count);
    CellNeighbors.resize(count);
    Opposite.resize(count);
    CellSites.resize(count);
    Keys.resize(count);
    Alive.assign(count, 1);
    Seen.assign(count, 0);
    VertexXors.resize(count);
    for (int k = 0; k < count; ++k)
    {
      const CellHandle c = Handles[k];
      Quadruple& v = CellVertices[k];
      for (int i = 0; i < 4; ++i)
      {
        v[i] = siteOf(c->vertex(i));
        if (v[i] >= 0)
        {
          SiteCells[v[i]].push_back(k);
        }
        CellNeighbors[k][i] = c->neighbor(i)->info().Value;
      }
      VertexXors[k] = v[0] ^ v[1] ^ v[2] ^ v[3];
      setKey(k);
    }
    for (int k = 0; k < count; ++k)
    {
      for (int i = 0; i < 4; ++i)
      {
        Opposite[k][i] = VertexXors[CellNeighbors[k][i]] ^ VertexXors[k] ^ CellVertices[k][i];
      }
    }
    // Each edge (u, v), u < v, walked once, taking u in the spatial order
    // (consecutive sites share cells), its ring kept in one buffer; then
    // each star is sized and filled. The edges of one u are consecutive;
    // the stars are filled taking u in ascending order, then v: every site
    // gets its lower neighbours first (ascending), then its higher: the
    // neighbours ascend.
    AllRings.clear();
    AllRings.reserve(6 * static_cast<std::size_t>(count)); // each cell is on 6 rings at most
    AllEdges.clear();
    FirstEdge.resize(n);
    Degree.assign(n, 0);
    RingTotal.assign(n, 0);
    for (int u : WalkOrder)
    {
      FirstEdge[u] = static_cast<int>(AllEdges.size());
      edgesOf(u, u);
      for (const auto& [v, start] : Edges)
      {
        const int begin = static_cast<int>(AllRings.size());
        walkRing(u, v, start, AllRings);
        const int m = static_cast<int>(AllRings.size()) - begin;
        AllEdges.push_back({ u, v, begin });
        ++Degree[u];
        ++Degree[v];
        RingTotal[u] += m;
        RingTotal[v] += m;
      }
    }
    AllEdges.push_back({ -1, -1, static_cast<int>(AllRings.size()) }); // ends the last ring
    for (int i = 0; i < n; ++i)
    {
      Delaunay3D::SiteStar& star = Stars[i];
      star.Neighbors.resize(Degree[i]);
      star.RingOffsets.resize(Degree[i] + 1);
      star.RingOffsets[0] = 0;
      star.RingCells.resize(RingTotal[i]);
      Degree[i] = 0; // now: the edges written
    }
    const auto write = [&](int i, int neighbor, const int* ring, int m)
    {
      Delaunay3D::SiteStar& star = Stars[i];
      const int e = Degree[i]++;
      const int begin = star.RingOffsets[e];
      star.Neighbors[e] = neighbor;
      std::copy(ring, ring + m, star.RingCells.data() + begin);
      star.RingOffsets[e + 1] = begin + m;
    };
    for (int u = 0; u < n; ++u)
    {
      for (int e = FirstEdge[u]; AllEdges[e].U == u; ++e) // the last edge is -1's
      {
        const EdgeRing& edge = AllEdges[e];
        const int* ring = AllRings.data() + edge.Begin;
        const int m = AllEdges[e + 1].Begin - edge.Begin;
        write(edge.U, edge.V, ring, m);
        write(edge.V, edge.U, ring, m);
      }
    }
  }

  // Edges: the neighbours v > above of site u (ascending), each with a
  // cell containing the edge (u, v).
  void edgesOf(int u, int above)
  {
    if (Listed.size() != Vertices.size() || ++ListStamp == 0)
    {
      Listed.assign(Vertices.size(), 0);
      ListStamp = 1;
    }
    Edges.clear();
    for (int c : SiteCells[u])
    {
      for (int v : CellVertices[c])
      {
        if (v > above && v != u && Listed[v] != ListStamp)
        {
          Listed[v] = ListStamp;
          Edges.emplace_back(v, c);
        }
      }
    }
    std::sort(Edges.begin(), Edges.end());
  }

  // Appends the cells around edge (u, v) to `ring`, walking from `start`,
  // in the canonical order: from the cell with the smallest sorted sites,
  // towards the smaller of its two ring neighbours (infinite cells count
  // as the largest, and are written as -1), so that it depends neither on
  // CGAL nor on the numbering; written once for the stars of both ends.
  void walkRing(int u, int v, int start, std::vector<int>& ring) const
  {
    const auto position = [&](int c, int s)
    {
      const auto& q = CellVertices[c];
      return q[0] == s ? 0 : q[1] == s ? 1 : q[2] == s ? 2 : 3;
    };
    // Leave the current cell through the facet opposite w (it holds u, v
    // and z); in the next cell the new vertex w' is opposite the facet we
    // came through; continue with (w, z) = (z, w').
    int w = -2, z = -2;
    for (int s : CellVertices[start])
    {
      if (s != u && s != v)
      {
        (w == -2 ? w : z) = s;
      }
    }
    const std::size_t offset = ring.size();
    int current = start, first = 0;
    CellKey smallest = Keys[start];
    for (int guard = 0; guard < 100000; ++guard)
    {
      ring.push_back(isFinite(Keys[current]) ? current : -1);
      const int next = CellNeighbors[current][position(current, w)];
      if (next == start)
      {
        break;
      }
      if (before(Keys[next], smallest))
      {
        smallest = Keys[next];
        first = static_cast<int>(ring.size() - offset);
      }
      // The next cell holds u, v, z and one more vertex (-1: infinite).
      const Quadruple& q = CellVertices[next];
      const int fresh = q[0] ^ q[1] ^ q[2] ^ q[3] ^ u ^ v ^ z;
      w = z;
      z = fresh;
      current = next;
    }
    // In place: forwards is the rotation that brings `first` to the front
    // (three reversals), backwards is first, first - 1, ..., 0, m - 1, ...,
    // first + 1 (two).
    int* walk = ring.data() + offset;
    const int m = static_cast<int>(ring.size() - offset);
    const auto key = [&](int c) { return c < 0 ? LastKey : Keys[c]; };
    if (m > 2 && before(key(walk[(first + m - 1) % m]), key(walk[(first + 1) % m])))
    {
      std::reverse(walk, walk + first + 1);
      std::reverse(walk + first + 1, walk + m);
    }
    else if (first > 0)
    {
      std::reverse(walk, walk + first);
      std::reverse(walk + first, walk + m);
      std::reverse(walk, walk + m);
    }
  }

  // Appends the edge to `neighbor` with its ring.
  static void appendEdge(Delaunay3D::SiteStar& star, int neighbor, const std::vector<int>& ring)
  {
    star.Neighbors.push_back(neighbor);
    star.RingCells.insert(star.RingCells.end(), ring.begin(), ring.end());
    star.RingOffsets.push_back(static_cast<int>(star.RingCells.size()));
  }

  // After a repair: the cells incident to the `touched` sites (every cell
  // CGAL created or deleted has all its vertices among them, and so has
  // every cell whose neighbours changed) are numbered or re-read, the
  // numbers of the deleted ones freed, and the touched sites' stars walked
  // again; the rest is unchanged. False if a neighbour of a re-read cell
  // has no number (the touched set was too small; the caller re-exports).
  bool exportTouched(const std::vector<int>& touched)
  {
    ++Stamp;
    // Scratch kept between repairs (the lists swap storage with SiteCells).
    std::vector<CellHandle>& incident = IncidentScratch;
    std::vector<int>& reread = RereadScratch;
    std::vector<int>& candidates = CandidateScratch;
    std::vector<std::vector<int>>& lists = ListScratch;
    reread.clear();
    candidates.clear();
    if (lists.size() < touched.size())
    {
      lists.resize(touched.size());
    }
    for (std::size_t t = 0; t < touched.size(); ++t)
    {
      lists[t].clear();
    }
    for (std::size_t t = 0; t < touched.size(); ++t)
    {
      const int s = touched[t];
      incident.clear();
      T.incident_cells(Vertices[s], std::back_inserter(incident));
      for (CellHandle c : incident)
      {
        const int k = c->info().Value >= 0 ? c->info().Value : newNumber(c);
        if (Seen[k] != Stamp)
        {
          Seen[k] = Stamp;
          reread.push_back(k);
        }
        lists[t].push_back(k);
      }
      candidates.insert(candidates.end(), SiteCells[s].begin(), SiteCells[s].end());
    }
    for (int k : candidates)
    {
      if (Seen[k] != Stamp && Alive[k])
      {
        freeNumber(k); // was incident to a touched site, is no more: deleted
      }
    }
    for (int k : reread)
    {
      const CellHandle c = Handles[k];
      for (int i = 0; i < 4; ++i)
      {
        if (c->neighbor(i)->info().Value < 0)
        {
          return false;
        }
      }
      record(k);
    }
    for (std::size_t t = 0; t < touched.size(); ++t)
    {
      std::sort(lists[t].begin(), lists[t].end());
      SiteCells[touched[t]].swap(lists[t]);
    }
    std::vector<int>& ring = RingScratch;
    for (int u : touched)
    {
      Delaunay3D::SiteStar& star = Stars[u];
      star.Neighbors.clear();
      star.RingOffsets.assign(1, 0);
      star.RingCells.clear();
      edgesOf(u, -1);
      for (const auto& [v, start] : Edges)
      {
        ring.clear();
        walkRing(u, v, start, ring);
        appendEdge(star, v, ring);
      }
    }
    return true;
  }

  // The exact Delaunay check of the numbered cells at `sites`: every
  // finite cell positively oriented, every facet between finite cells
  // locally Delaunay (the neighbour's opposite vertex not strictly inside
  // the circumsphere), every hull edge convex (across two hull facets, the
  // opposite vertex not strictly outside the plane). For each failing cell
  // or facet, the site that moved farthest since `previous` is blamed
  // (re-inserting it is the likeliest repair); `failing` lists the blamed
  // sites, ascending. Returns false, the list incomplete, as soon as more
  // than `maximum` sites are blamed: the caller rebuilds then, and the rest
  // of the check would be wasted (early L-BFGS steps blame a third of the
  // sites). The tests are independent and run in parallel chunks; a site
  // is counted once, when its flag is first set, so the count only grows
  // and whether the check stops does not depend on the scheduling.
  bool failingSites(const Eigen::VectorXd& sites, const Eigen::VectorXd& previous,
    std::size_t maximum, std::vector<int>& failing)
  {
    // The finite facet of an infinite cell, as DT3::side_of_sphere orders it.
    static constexpr int hullFacet[4][3] = { { 2, 1, 3 }, { 2, 3, 0 }, { 1, 0, 3 }, { 0, 1, 2 } };
    const std::size_t n = Vertices.size();
    if (BlamedSize != n)
    {
      Blamed = std::make_unique<std::atomic<unsigned char>[]>(n);
      BlamedSize = n;
    }
    for (std::size_t i = 0; i < n; ++i)
    {
      Blamed[i].store(0, std::memory_order_relaxed);
    }
    std::atomic<std::size_t> blamed{ 0 };
    const auto stopped = [&]() { return blamed.load(std::memory_order_relaxed) > maximum; };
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
        const double d = (sites.segment<3>(3 * v[k]) - previous.segment<3>(3 * v[k])).squaredNorm();
        if (d > largest)
        {
          largest = d;
          worst = v[k];
        }
      }
      if (Blamed[worst].exchange(1, std::memory_order_relaxed) == 0)
      {
        blamed.fetch_add(1, std::memory_order_relaxed);
      }
    };
    const auto point = [&](int s) { return site(sites, s); };
    const auto coordinates = [&](int s) { return sites.data() + 3 * static_cast<Eigen::Index>(s); };
    const int count = static_cast<int>(Handles.size());
    // One pass over the cells (so that a check bound for a rebuild stops
    // after the first `maximum` blamed sites, wherever they fail). A finite
    // cell tests its orientation; an inverted one fails, and so does each
    // of its facets between finite cells (the sphere test would be
    // meaningless), blamed as if tested from the lower-numbered side, i.e.
    // with that side's five sites in that order (ties in the displacement
    // go to the first). A positively oriented cell tests its facets towards
    // higher-numbered finite cells; a failure there next to an inverted
    // neighbour blames the same five sites as the neighbour does. So the
    // blamed sites are those of a check that tests every orientation first.
    tbb::parallel_for(tbb::blocked_range<int>(0, count, 4096),
      [&](const tbb::blocked_range<int>& range)
      {
        CircumsphereFilter filter;
        for (int c = range.begin(); c < range.end() && !stopped(); ++c)
        {
          if (!Alive[c])
          {
            continue;
          }
          const Quadruple& v = CellVertices[c];
          const Quadruple& across = CellNeighbors[c];
          if (isFinite(Keys[c]))
          {
            filter.set(coordinates(v[0]), coordinates(v[1]), coordinates(v[2]), coordinates(v[3]));
            const int sign = filter.orientation();
            const bool inverted = sign != 0 ? sign < 0
                                            : CGAL::orientation(point(v[0]), point(v[1]),
                                                point(v[2]), point(v[3])) != CGAL::POSITIVE;
            if (inverted)
            {
              blame(v.data(), 4);
              for (int i = 0; i < 4; ++i)
              {
                const int o = Opposite[c][i];
                if (o < 0)
                {
                  continue;
                }
                const int a = across[i];
                if (a > c)
                {
                  const int five[5] = { v[0], v[1], v[2], v[3], o };
                  blame(five, 5);
                }
                else
                {
                  const Quadruple& w = CellVertices[a];
                  const Quadruple& back = CellNeighbors[a];
                  const int j = back[0] == c ? 0 : back[1] == c ? 1 : back[2] == c ? 2 : 3;
                  const int five[5] = { w[0], w[1], w[2], w[3], Opposite[a][j] };
                  blame(five, 5);
                }
              }
              continue;
            }
            for (int i = 0; i < 4; ++i)
            {
              const int o = Opposite[c][i];
              // Each facet between finite cells once; finite-infinite pairs
              // are covered by the orientation of the finite cell.
              if (o < 0 || across[i] < c)
              {
                continue;
              }
              // For a positively oriented cell the positive side is the inside.
              // The filter answers where the sign is certain (and so not
              // zero). Co-spherical: CGAL's symbolic perturbation decides,
              // as in its insertions and removals, which assume a Delaunay
              // triangulation in that sense (a removal from one that is
              // Delaunay only without it fails: CGAL's hole retriangulation
              // does not match).
              const int certain = filter.sideOfSphere(coordinates(o));
              bool fails;
              if (certain != 0)
              {
                fails = certain > 0;
              }
              else
              {
                const CGAL::Oriented_side side = CGAL::side_of_oriented_sphere(
                  point(v[0]), point(v[1]), point(v[2]), point(v[3]), point(o));
                fails = side == CGAL::ON_POSITIVE_SIDE ||
                  (side == CGAL::ON_ORIENTED_BOUNDARY &&
                    T.side_of_sphere(Handles[c], point(o), true) == CGAL::ON_BOUNDED_SIDE);
              }
              if (fails)
              {
                const int five[5] = { v[0], v[1], v[2], v[3], o };
                blame(five, 5);
              }
            }
            continue;
          }
          const int k = static_cast<int>(std::find(v.begin(), v.end(), -1) - v.begin());
          const CPoint a = point(v[hullFacet[k][0]]), b = point(v[hullFacet[k][1]]),
                       d = point(v[hullFacet[k][2]]);
          for (int i = 0; i < 4; ++i)
          {
            // Across the facets through the infinite vertex: the next hull facet.
            if (i == k || across[i] < c)
            {
              continue;
            }
            const CPoint e = point(Opposite[c][i]);
            const CGAL::Orientation o = CGAL::orientation(a, b, d, e);
            if (o == CGAL::POSITIVE ||
              (o == CGAL::COPLANAR &&
                T.side_of_sphere(Handles[c], e, true) == CGAL::ON_BOUNDED_SIDE))
            {
              const int four[4] = { v[hullFacet[k][0]], v[hullFacet[k][1]], v[hullFacet[k][2]],
                Opposite[c][i] };
              blame(four, 4);
            }
          }
        }
      });
    if (stopped())
    {
      return false;
    }
    failing.clear();
    for (std::size_t i = 0; i < n; ++i)
    {
      if (Blamed[i].load(std::memory_order_relaxed))
      {
        failing.push_back(static_cast<int>(i));
      }
    }
    return true;
  }

  // The same exact tests, on the CGAL triangulation itself, for the cells
  // incident to the `region` sites only (their orientation, and each of
  // their facets against the neighbour's opposite vertex, hull facets
  // included: side_of_sphere of an infinite cell tests the hull plane).
  // After re-inserting vertices, every cell CGAL made is incident to a moved
  // vertex or to one of its former neighbours (the retriangulated hole), so
  // the region of those covers every test that can have changed.
  // Cells that the call `done` (a stamp it returned in `stamp`; 0: none)
  // tested, and their facets, are skipped.
  std::vector<int> failingNear(const std::vector<int>& region, const Eigen::VectorXd& sites,
    const Eigen::VectorXd& previous, unsigned done, unsigned& stamp)
  {
    stamp = ++CheckStamp;
    const auto skipped = [&](CellHandle c) { return done != 0 && c->info().Checked == done; };
    std::vector<CellHandle> cells, incident;
    for (int s : region)
    {
      incident.clear();
      T.incident_cells(Vertices[s], std::back_inserter(incident));
      for (CellHandle c : incident)
      {
        if (c->info().Checked != stamp && !skipped(c))
        {
          c->info().Checked = stamp;
          cells.push_back(c);
        }
      }
    }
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
    // A CGAL point's coordinates (Epick stores them as three doubles).
    const auto coordinates = [](const CPoint& p) { return &*p.cartesian_begin(); };
    CircumsphereFilter filter;
    for (CellHandle c : cells)
    {
      const VertexHandle v[4] = { c->vertex(0), c->vertex(1), c->vertex(2), c->vertex(3) };
      const bool finite = !T.is_infinite(c);
      if (finite)
      {
        filter.set(coordinates(v[0]->point()), coordinates(v[1]->point()),
          coordinates(v[2]->point()), coordinates(v[3]->point()));
        const int sign = filter.orientation();
        if (sign < 0 ||
          (sign == 0 &&
            CGAL::orientation(v[0]->point(), v[1]->point(), v[2]->point(), v[3]->point()) !=
              CGAL::POSITIVE))
        {
          blame(v, 4);
          continue;
        }
      }
      for (int i = 0; i < 4; ++i)
      {
        const CellHandle n = c->neighbor(i);
        const VertexHandle opposite = n->vertex(n->index(c));
        if (T.is_infinite(opposite) || (!finite && !T.is_infinite(n)) || skipped(n))
        {
          continue; // a hull facet: the orientation of its finite cell covers it
        }
        // A finite cell, positively oriented: the filter answers where the
        // sign is certain, the exact (perturbed) predicate elsewhere.
        const int certain = finite ? filter.sideOfSphere(coordinates(opposite->point())) : 0;
        if (certain > 0 ||
          (certain == 0 &&
            T.side_of_sphere(c, opposite->point(), true) == CGAL::ON_BOUNDED_SIDE))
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

const Delaunay3D::SiteStar& Delaunay3D::star(Eigen::Index site) const
{
  return Internals->Stars[site];
}

void Delaunay3D::flattenStars() const
{
  if (FlatIsCurrent)
  {
    return;
  }
  const auto& stars = Internals->Stars;
  const std::size_t n = Internals->Valid ? Internals->Vertices.size() : 0;
  EdgeOffsets.assign(1, 0);
  EdgeNeighbors.clear();
  RingOffsets.assign(1, 0);
  RingCells.clear();
  for (std::size_t i = 0; i < n; ++i)
  {
    const SiteStar& s = stars[i];
    EdgeNeighbors.insert(EdgeNeighbors.end(), s.Neighbors.begin(), s.Neighbors.end());
    EdgeOffsets.push_back(static_cast<int>(EdgeNeighbors.size()));
    for (std::size_t k = 0; k < s.Neighbors.size(); ++k)
    {
      RingOffsets.push_back(static_cast<int>(RingCells.size()) + s.RingOffsets[k + 1]);
    }
    RingCells.insert(RingCells.end(), s.RingCells.begin(), s.RingCells.end());
  }
  FlatIsCurrent = true;
}

int Delaunay3D::edgeBegin(Eigen::Index site) const
{
  flattenStars();
  return EdgeOffsets[site];
}

int Delaunay3D::edgeNeighbor(int e) const
{
  flattenStars();
  return EdgeNeighbors[e];
}

int Delaunay3D::ringBegin(int e) const
{
  flattenStars();
  return RingOffsets[e];
}

int Delaunay3D::ringEnd(int e) const
{
  flattenStars();
  return RingOffsets[e + 1];
}

const std::vector<int>& Delaunay3D::ringCells() const
{
  flattenStars();
  return RingCells;
}

bool Delaunay3D::isValid() const
{
  return Internals->Valid && Internals->T.is_valid(false);
}

// Measured (BENCHMARKS.md, "... the repair limit measured"; cvt_benchmark_volumecvt 2000
// --case threshold, best CPU time of 7, every site offset by a random
// fraction of the spacing, from random and from optimized sites): the
// Delaunay update rebuilt costs 10-11 ms, repaired 6.6 ms at 8 blamed
// sites, 10.2-11.2 ms at 14-16, 18-21 ms at 34-46, 33-41 ms at 140: the
// costs cross at ~15 blamed sites of 2000, n / 128 (it was n / 20). The
// floor of 8 keeps repairs of a few jumps in small diagrams (a few ms).
std::size_t Delaunay3D::defaultRepairLimit(Eigen::Index sites)
{
  return std::max<std::size_t>(8, static_cast<std::size_t>(sites / 128));
}

Delaunay3D::Update Delaunay3D::update(const Eigen::VectorXd& sites)
{
  checkSpaceSites(sites);
  const Eigen::Index n = sites.size() / 3;
  Impl& d = *Internals;
  FlatIsCurrent = false;
  const auto rebuild = [&]()
  {
    d.build(sites);
    ++Stats.Builds;
    d.exportAll();
    return Update::Built;
  };
  if (!d.Valid || static_cast<Eigen::Index>(d.Vertices.size()) != n || d.T.dimension() < 3)
  {
    return rebuild();
  }

  // Past RepairLimit blamed sites the triangulation is rebuilt: a CGAL
  // move is a removal and an insertion, the moves cascade (2.5-3 per
  // blamed site), and each touches ~30 stars, so a repair costs ~0.5 ms
  // per blamed site where a rebuild costs ~5 us per site (2000 sites).
  const std::size_t limit = RepairLimit > 0 ? RepairLimit : defaultRepairLimit(n);
  const Eigen::VectorXd previous = d.Sites;
  d.setPoints(sites);
  std::vector<int> failing;
  if (!d.failingSites(sites, previous, limit, failing))
  {
    Stats.Blamed = -1;
    return rebuild();
  }
  Stats.Blamed = static_cast<long long>(failing.size());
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
  // the cells around every site touched by the repair are checked once
  // more: the other tests passed the first check and their cells and
  // points have not changed since.
  Eigen::VectorXd valid = previous;
  std::vector<char> moved(n, 0), touchedFlag(n, 0);
  std::vector<int> region, touched;
  std::vector<VertexHandle> around;
  const auto touch = [&](int s)
  {
    if (!touchedFlag[s])
    {
      touchedFlag[s] = 1;
      touched.push_back(s);
    }
  };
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
            touch(a->info());
          }
        }
        const VertexHandle r = d.T.move(v, site(sites, s));
        if (r != v)
        {
          d.Valid = false;
          coincident(r->info(), s);
        }
        if (d.T.dimension() < 3)
        {
          break;
        }
        // Its new neighbours: the cells deleted by the insertion had their
        // vertices among them.
        around.clear();
        d.T.adjacent_vertices(v, std::back_inserter(around));
        for (VertexHandle a : around)
        {
          if (!d.T.is_infinite(a))
          {
            touch(a->info());
          }
        }
        moved[s] = 1;
        region.push_back(s);
        touch(s);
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
      unsigned checked = 0, unused = 0;
      failing = d.failingNear(region, sites, valid, 0, checked);
      if (failing.empty())
      {
        failing = d.failingNear(touched, sites, valid, checked, unused);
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
  std::sort(touched.begin(), touched.end());
  if (!d.exportTouched(touched))
  {
    d.exportAll();
  }
  return Update::Repaired;
}

} // namespace cvt
