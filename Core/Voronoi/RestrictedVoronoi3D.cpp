#include "Voronoi/RestrictedVoronoi3D.h"

#include "Common/Errors.h"
#include "Delaunay/Delaunay3D.h"
#include "Integration/TetrahedronIntegrals.h"
#include "Integration/TriangleMoments3D.h"
#include "Voronoi/ClippedVoronoi3D.h"
#include "Voronoi/ConvexPolytope.h"
#include "Voronoi/MergeCellPieces3D.h"

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>

namespace cvt
{
namespace
{

using Triplet = Eigen::Triplet<double>;

// Circumcentre of the tetrahedron (a, b, c, d) (not degenerate: Delaunay
// cells are positively oriented).
Eigen::Vector3d circumcentre(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
  const Eigen::Vector3d& c, const Eigen::Vector3d& d)
{
  const Eigen::Vector3d u = b - a, v = c - a, w = d - a;
  const Eigen::Vector3d vw = v.cross(w), wu = w.cross(u), uv = u.cross(v);
  const double denominator = 2.0 * u.dot(vw);
  return a + (u.squaredNorm() * vw + v.squaredNorm() * wu + w.squaredNorm() * uv) / denominator;
}

// rho = Offset + Gradient . x on one tetrahedron of the domain mesh.
struct LinearPiece
{
  Eigen::Vector3d Gradient = Eigen::Vector3d::Zero();
  double Offset = 0.0;
  double operator()(const Eigen::Vector3d& x) const { return Offset + Gradient.dot(x); }
};

// Receives the pieces when the cells are wanted as polyhedra.
struct PieceSink
{
  std::vector<RestrictedVoronoi3D::CellPiece> Pieces;
};

struct Scratch
{
  ConvexPolytope Cell, Piece;
  // buildCell(): the polytope vertex of each Delaunay cell (circumcentre),
  // valid where LocalStamp equals Stamp (no clearing per cell).
  std::vector<int> LocalVertex;
  std::vector<unsigned> LocalStamp;
  unsigned Stamp = 0;
  std::vector<int> Face, Tetrahedra;
  std::vector<CellPiece3D> Pieces; // one cell's pieces, for output
  std::vector<Eigen::Vector4d> Bisectors; // (n, h): the cell is n . x <= h for all
  // Non-convex mode, per domain vertex: bit k set when it lies strictly
  // beyond Bisectors[k] (Beyond) or exactly on it (On); valid where
  // VertexStamp equals VertexRound (no clearing per cell).
  std::vector<std::uint64_t> VertexBeyond, VertexOn;
  std::vector<unsigned> VertexStamp;
  unsigned VertexRound = 0;
  // reachTetrahedra(): tetrahedra met in the walk, where TetrahedronStamp
  // equals TetrahedronRound; the boundary triangles near the cell.
  std::vector<unsigned> TetrahedronStamp;
  unsigned TetrahedronRound = 0;
  std::vector<int> BoundaryNear;
};

// Where a domain tetrahedron lies against a cell.
enum class TetrahedronSide
{
  Inside,
  Outside,
  Straddles
};

// A domain tetrahedron against a cell: its side; the bisectors it
// straddles (bits); whether a face of it lies exactly in a bisector plane.
struct TetrahedronClass
{
  TetrahedronSide Side;
  std::uint64_t Straddled;
  bool Flush;
};

// The outward faces of a positive tetrahedron, face f opposite vertex f
// (as in PolyhedronDomain and the tetrahedron planes).
constexpr int TetrahedronFaceVertices[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 },
  { 0, 2, 1 } };

// Orients the faces of a closed polyhedron outward. Combinatorially where
// the faces form a closed manifold: faces sharing an edge must run through it
// in opposite directions (breadth-first from face 0), then all are flipped if
// the divergence-theorem volume is negative. Per-face orientation against
// the vertex mean (Newell normal) is unreliable for the thin faces of
// slivers, so it is only the fallback for surfaces that are not closed.
void orientOutward(const std::vector<Point3>& vertices, std::vector<std::vector<int>>& faces)
{
  const auto newell = [&](const std::vector<int>& face)
  {
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < face.size(); ++k)
    {
      normal += vertices[face[k]].cross(vertices[face[(k + 1) % face.size()]]);
    }
    return normal;
  };
  // Undirected edge -> (face, forward) uses.
  std::map<std::pair<int, int>, std::vector<std::pair<int, bool>>> uses;
  for (std::size_t f = 0; f < faces.size(); ++f)
  {
    const auto& face = faces[f];
    for (std::size_t k = 0; k < face.size(); ++k)
    {
      const int a = face[k], b = face[(k + 1) % face.size()];
      uses[{ std::min(a, b), std::max(a, b) }].emplace_back(static_cast<int>(f), a < b);
    }
  }
  bool manifold = !faces.empty();
  for (const auto& u : uses)
  {
    manifold = manifold && u.second.size() == 2 && u.second[0].first != u.second[1].first;
  }
  if (manifold)
  {
    std::vector<int> flip(faces.size(), -1); // 1: reverse face f
    std::vector<int> queue = { 0 };
    flip[0] = 0;
    for (std::size_t q = 0; q < queue.size(); ++q)
    {
      const int f = queue[q];
      const auto& face = faces[f];
      for (std::size_t k = 0; k < face.size(); ++k)
      {
        const int a = face[k], b = face[(k + 1) % face.size()];
        for (const auto& [g, forward] : uses[{ std::min(a, b), std::max(a, b) }])
        {
          if (g == f)
          {
            continue;
          }
          // After flipping, f runs a->b iff (a < b) == !flip[f]; g must run the other way.
          const bool fForward = (a < b) != (flip[f] == 1);
          const int want = (forward == fForward) ? 1 : 0;
          if (flip[g] < 0)
          {
            flip[g] = want;
            queue.push_back(g);
          }
          else if (flip[g] != want)
          {
            manifold = false; // not orientable: fall back below
          }
        }
      }
    }
    for (int value : flip)
    {
      manifold = manifold && value >= 0; // connected
    }
    if (manifold)
    {
      double volume = 0.0;
      for (std::size_t f = 0; f < faces.size(); ++f)
      {
        if (flip[f] == 1)
        {
          std::reverse(faces[f].begin(), faces[f].end());
        }
        volume += vertices[faces[f][0]].dot(newell(faces[f]));
      }
      if (volume < 0.0)
      {
        for (auto& face : faces)
        {
          std::reverse(face.begin(), face.end());
        }
      }
      return;
    }
  }
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Point3& v : vertices)
  {
    centre += v;
  }
  centre /= std::max<double>(1.0, static_cast<double>(vertices.size()));
  for (auto& face : faces)
  {
    Eigen::Vector3d faceCentre = Eigen::Vector3d::Zero();
    for (int v : face)
    {
      faceCentre += vertices[v];
    }
    faceCentre /= static_cast<double>(face.size());
    if (newell(face).dot(faceCentre - centre) < 0.0)
    {
      std::reverse(face.begin(), face.end());
    }
  }
}

} // namespace

struct RestrictedVoronoi3D::Impl
{
  const PolyhedronDomain& Domain;
  Density Rho;
  bool ConvexMode = false; // clip by face planes; else by tetrahedra
  double Scale = 1.0;      // domain diameter

  ConvexPolytope DomainPolytope;                 // convex mode
  std::vector<std::array<Eigen::Vector4d, 4>> TetrahedronPlanes; // tet mode: (n, offset)
  std::vector<LinearPiece> LinearRho;           // piecewise-linear density per tet
  // Tet mode: the tetrahedron each boundary triangle is a face of, and
  // whether every boundary face of the tetrahedra is such a triangle (then
  // cells find their tetrahedra by a walk, reachTetrahedra()).
  std::vector<int> BoundaryTetrahedron;
  bool WalkTetrahedra = false;

  Delaunay3D Triangulation;
  bool TriangulationCurrent = false; // of Sites
  std::unique_ptr<ClippedVoronoi3D> Clipper; // convex mode, rho constant
  bool NeighborClipping = true;
  // Evaluations left to clip before the triangulation is tried again, and
  // how many that was last time (doubled, up to 64, while tries rebuild).
  int ClipCountdown = 1, ClipBackoff = 1;
  // And a try waits until the clipped cells' neighbours have settled: at
  // most this fraction of the cells changed since the evaluation before.
  // Before, a triangulation is rebuilt at every try (measured at 2000
  // sites: hundreds of cells change per L-BFGS step early on, a few or
  // none once a kept triangulation pays; in Example 5 at 1000, 2000 and
  // 4000 sites, 1 in 1000 rebuilt fewer times than 1 in 200, and ran
  // faster or as fast).
  static constexpr double SettledFraction = 1.0 / 1000.0;
  Eigen::VectorXd Sites, Masses, Centroids, Energies, FirstMoments;
  double Energy = 0.0;
  std::vector<Eigen::Vector3d> Circumcentres;
  // Convex mode, per circumcentre: bit p set unless it lies inside face
  // plane p by a margin (all bits when there are more than 64 planes or
  // it is not finite); 0: inside the domain.
  std::vector<std::uint64_t> CircumcentreBeyond;
  std::vector<char> Interior;
  Eigen::SparseMatrix<double> Hessian;
  std::vector<std::vector<Triplet>> SiteTriplets;
  tbb::enumerable_thread_specific<Scratch> Scratches;
  std::vector<int> SiteOrder; // orderSites()
  long long OrderedAtBuild = -1;

  Impl(const PolyhedronDomain& domain, const Density& density) : Domain(domain), Rho(density)
  {
    Scale = (domain.upperCorner() - domain.lowerCorner()).norm();
    const auto& vertices = domain.vertices();
    const auto& tets = domain.tetrahedra();
    if (density.kind() == Density::Kind::PiecewiseLinear)
    {
      if (!domain.hasUserTetrahedra())
      {
        throw InvalidDensityError("a piecewise-linear density needs a tetrahedral-mesh domain "
                                  "(values at its vertices)");
      }
      density.checkVertexCount(vertices.size());
      LinearRho.resize(tets.size());
      for (std::size_t t = 0; t < tets.size(); ++t)
      {
        const auto& v = tets[t];
        const auto& r = density.vertexValues();
        Eigen::Matrix3d a;
        Eigen::Vector3d b;
        for (int k = 0; k < 3; ++k)
        {
          a.row(k) = (vertices[v[k + 1]] - vertices[v[0]]).transpose();
          b[k] = r[v[k + 1]] - r[v[0]];
        }
        LinearRho[t].Gradient = a.partialPivLu().solve(b);
        LinearRho[t].Offset = r[v[0]] - LinearRho[t].Gradient.dot(vertices[v[0]]);
      }
    }
    ConvexMode = domain.isConvex() && density.kind() != Density::Kind::PiecewiseLinear;
    if (ConvexMode)
    {
      // Constant rho only: with a density function the two paths integrate
      // by quadrature over different tetrahedra, which differ by the rule's
      // error (1e-4 of the energy for a steep Gaussian at 2000 sites), and
      // an optimizer must not see the energy jump as the path changes.
      if (density.kind() == Density::Kind::Constant)
      {
        Clipper = std::make_unique<ClippedVoronoi3D>(domain, density);
      }
      // The box cut by the distinct face planes: one face per plane (the
      // boundary triangles of one flat side would give coplanar faces).
      const Eigen::Vector3d margin = Eigen::Vector3d::Constant(0.01 * Scale);
      DomainPolytope.setBox(domain.lowerCorner() - margin, domain.upperCorner() + margin, -1);
      for (const auto& plane : domain.facePlanes())
      {
        DomainPolytope.clip(plane.Normal, plane.Offset, -1);
      }
    }
    else
    {
      static constexpr int faces[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };
      TetrahedronPlanes.resize(tets.size());
      for (std::size_t t = 0; t < tets.size(); ++t)
      {
        for (int f = 0; f < 4; ++f)
        {
          const Eigen::Vector3d& a = vertices[tets[t][faces[f][0]]];
          const Eigen::Vector3d& b = vertices[tets[t][faces[f][1]]];
          const Eigen::Vector3d& c = vertices[tets[t][faces[f][2]]];
          const Eigen::Vector3d n = (b - a).cross(c - a);
          TetrahedronPlanes[t][f] << n, n.dot(a);
        }
      }
      findBoundaryTetrahedra();
    }
  }

  // BoundaryTetrahedron and WalkTetrahedra: the tetrahedron faces without a
  // neighbour, matched to the boundary triangles by their vertex triples.
  void findBoundaryTetrahedra()
  {
    const auto& tets = Domain.tetrahedra();
    const auto& neighbors = Domain.tetrahedronNeighbors();
    const auto& triangles = Domain.boundaryTriangles();
    std::vector<std::pair<std::array<int, 3>, int>> faces; // sorted vertices, tetrahedron
    for (std::size_t t = 0; t < tets.size(); ++t)
    {
      for (int f = 0; f < 4; ++f)
      {
        if (neighbors[t][f] < 0)
        {
          std::array<int, 3> key;
          for (int k = 0; k < 3; ++k)
          {
            key[k] = tets[t][TetrahedronFaceVertices[f][k]];
          }
          std::sort(key.begin(), key.end());
          faces.emplace_back(key, static_cast<int>(t));
        }
      }
    }
    std::sort(faces.begin(), faces.end());
    BoundaryTetrahedron.assign(triangles.size(), -1);
    std::size_t matched = 0;
    for (std::size_t b = 0; b < triangles.size(); ++b)
    {
      std::array<int, 3> key = triangles[b];
      std::sort(key.begin(), key.end());
      const auto it = std::lower_bound(faces.begin(), faces.end(), std::make_pair(key, -1));
      if (it != faces.end() && it->first == key)
      {
        BoundaryTetrahedron[b] = it->second;
        ++matched;
      }
    }
    WalkTetrahedra = matched == triangles.size() && faces.size() == triangles.size();
  }

  Eigen::Vector3d site(int i) const { return Sites.segment<3>(3 * i); }

  // The triangulation of Sites, after evaluations that did without it.
  void ensureTriangulation()
  {
    if (!TriangulationCurrent)
    {
      Triangulation.update(Sites);
      TriangulationCurrent = true;
    }
  }

  // Adds the tetrahedron (r, a, b, c) to the moments about p; `tet` is the
  // domain tetrahedron it lies in (piecewise-linear rho), or -1.
  void addTetrahedron(const Eigen::Vector3d& r, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
    const Eigen::Vector3d& c, const Eigen::Vector3d& p, int tet, CellMoments& m) const
  {
    switch (Rho.kind())
    {
      case Density::Kind::Constant:
        addConstantDensityTetrahedron(r - p, a - p, b - p, c - p,
          std::abs(tetrahedronVolume(r, a, b, c)), Rho.constantValue(), m);
        return;
      case Density::Kind::PiecewiseLinear:
      {
        const LinearPiece& rho = LinearRho[tet];
        const Eigen::Vector3d u[4] = { r - p, a - p, b - p, c - p };
        const double values[4] = { rho(r), rho(a), rho(b), rho(c) };
        addLinearDensityTetrahedron(u, values, std::abs(tetrahedronVolume(r, a, b, c)), m);
        return;
      }
      case Density::Kind::Function:
      {
        const Eigen::Vector3d v[4] = { r, a, b, c };
        addFunctionDensityTetrahedron(v, p, Rho, Rho.subdivisions(), m);
        return;
      }
    }
  }

  // Adds the face triangle (a, b, c) between sites i and j to the Hessian
  // blocks: H_ij += (2/L)(M2 - M1 D^T), H_ii -= (2/L) M2 (moments about x_i).
  void addFaceTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
    int i, int j, int tet, Eigen::Matrix3d& hii, std::vector<Triplet>& triplets) const
  {
    const Eigen::Vector3d xi = site(i), d = site(j) - xi;
    TriangleMoments3D m;
    switch (Rho.kind())
    {
      case Density::Kind::Constant:
        addConstantDensityTriangle(a - xi, b - xi, c - xi, Rho.constantValue(), m);
        break;
      case Density::Kind::PiecewiseLinear:
      {
        const LinearPiece& rho = LinearRho[tet];
        const Eigen::Vector3d u[3] = { a - xi, b - xi, c - xi };
        const double values[3] = { rho(a), rho(b), rho(c) };
        addLinearDensityTriangle(u, values, m);
        break;
      }
      case Density::Kind::Function:
      {
        const Eigen::Vector3d v[3] = { a, b, c };
        addFunctionDensityTriangle(v, xi, Rho, Rho.subdivisions(), m);
        break;
      }
    }
    if (m.Mass == 0.0)
    {
      return;
    }
    const double factor = 2.0 / d.norm();
    hii -= factor * m.SecondMoment;
    const Eigen::Matrix3d hij = factor * (m.SecondMoment - m.FirstMoment * d.transpose());
    for (int k = 0; k < 3; ++k)
    {
      for (int l = 0; l < 3; ++l)
      {
        triplets.emplace_back(3 * i + k, 3 * j + l, hij(k, l));
      }
    }
  }

  // Integrates a convex piece of cell i (fan tetrahedra from its vertex
  // mean) into m, and its Voronoi faces into the Hessian blocks.
  void addPiece(const ConvexPolytope& p, int i, int tet, CellMoments& m, bool hessian,
    Eigen::Matrix3d& hii, std::vector<Triplet>& triplets) const
  {
    const Eigen::Vector3d xi = site(i), r = p.vertexMean();
    for (int f = 0; f < p.numberOfFaces(); ++f)
    {
      const int begin = p.faceBegin(f), end = p.faceEnd(f);
      const Eigen::Vector3d& a = p.vertex(p.faceVertex(begin));
      const int j = p.faceLabel(f);
      for (int k = begin + 1; k + 1 < end; ++k)
      {
        const Eigen::Vector3d& b = p.vertex(p.faceVertex(k));
        const Eigen::Vector3d& c = p.vertex(p.faceVertex(k + 1));
        addTetrahedron(r, a, b, c, xi, tet, m);
        if (hessian && j >= 0)
        {
          addFaceTriangle(a, b, c, i, j, tet, hii, triplets);
        }
      }
    }
  }

  // The cell of site i as the intersection of the half-spaces n . x <= h
  // of the bisectors with its Delaunay neighbours (the faces of the cell;
  // a tetrahedron of the domain lies inside the start box of an unbounded
  // cell, so the box adds nothing).
  void bisectorsOf(int i, std::vector<Eigen::Vector4d>& bisectors) const
  {
    const Eigen::Vector3d xi = site(i);
    bisectors.clear();
    for (int j : Triangulation.star(i).Neighbors)
    {
      const Eigen::Vector3d xj = site(j), n = xj - xi;
      bisectors.emplace_back(n.x(), n.y(), n.z(), n.dot(0.5 * (xi + xj)));
    }
  }

  // Tetrahedron t against the cell: inside every bisector half-space
  // (closed), strictly outside one, or neither. Corners on a bisector
  // count as inside: the piece beyond it has no volume.
  TetrahedronSide classify(int t, const std::vector<Eigen::Vector4d>& bisectors) const
  {
    const Tetrahedron& tet = Domain.tetrahedra()[t];
    const std::vector<Point3>& v = Domain.vertices();
    bool inside = true;
    for (const Eigen::Vector4d& b : bisectors)
    {
      int out = 0;
      for (int k = 0; k < 4; ++k)
      {
        out += b.head<3>().dot(v[tet[k]]) > b[3];
      }
      if (out == 4)
      {
        return TetrahedronSide::Outside;
      }
      inside = inside && out == 0;
    }
    return inside ? TetrahedronSide::Inside : TetrahedronSide::Straddles;
  }

  // Cells of more than 64 bisectors: straddling tetrahedra are cut from
  // the cell, the others as classify() says.
  static TetrahedronClass fallbackClass(TetrahedronSide side)
  {
    return { side, 0, side == TetrahedronSide::Straddles };
  }

  // Starts the per-vertex bisector masks of a new cell (classifyByMasks).
  void beginVertexMasks(Scratch& s) const
  {
    const std::size_t n = Domain.vertices().size();
    if (s.VertexStamp.size() < n || ++s.VertexRound == 0)
    {
      s.VertexStamp.assign(n, 0);
      s.VertexBeyond.resize(n);
      s.VertexOn.resize(n);
      s.VertexRound = 1;
    }
  }

  // The bisectors of the cell domain vertex w lies strictly beyond (bits),
  // computed once per cell (with s.VertexOn[w], those it lies on).
  std::uint64_t vertexBeyond(int w, Scratch& s) const
  {
    if (s.VertexStamp[w] != s.VertexRound)
    {
      s.VertexStamp[w] = s.VertexRound;
      const Point3& p = Domain.vertices()[w];
      std::uint64_t b = 0, o = 0;
      for (std::size_t j = 0; j < s.Bisectors.size(); ++j)
      {
        const double d = s.Bisectors[j].head<3>().dot(p);
        b |= std::uint64_t(d > s.Bisectors[j][3]) << j;
        o |= std::uint64_t(d == s.Bisectors[j][3]) << j;
      }
      s.VertexBeyond[w] = b;
      s.VertexOn[w] = o;
    }
    return s.VertexBeyond[w];
  }

  // The domain tetrahedra not Outside cell i, ascending, into
  // s.Tetrahedra (vertex masks begun): a walk across tetrahedron faces
  // through such tetrahedra, from the site's tetrahedron and from those of
  // the boundary triangles in the cell's box [lo, hi] not wholly beyond
  // one bisector. It finds every tetrahedron that meets the interior of
  // the cell ∩ domain: each component of that either contains the site or
  // has a boundary (relative to the cell's interior) of positive area on
  // the domain boundary, and the tetrahedra meeting its interior are
  // connected through faces that meet it (a path in it crosses tetrahedra
  // through faces, generically). Tetrahedra touching the cell in a set of
  // no volume may be missed: they add nothing.
  void reachTetrahedra(const Eigen::Vector3d& xi, const Eigen::Vector3d& lo,
    const Eigen::Vector3d& hi, Scratch& s) const
  {
    const std::size_t n = Domain.tetrahedra().size();
    if (s.TetrahedronStamp.size() < n || ++s.TetrahedronRound == 0)
    {
      s.TetrahedronStamp.assign(n, 0);
      s.TetrahedronRound = 1;
    }
    std::vector<int>& found = s.Tetrahedra;
    found.clear();
    const auto visit = [&](int t)
    {
      if (t >= 0 && s.TetrahedronStamp[t] != s.TetrahedronRound)
      {
        s.TetrahedronStamp[t] = s.TetrahedronRound;
        if (classifyByMasks(t, s).Side != TetrahedronSide::Outside)
        {
          found.push_back(t);
        }
      }
    };
    visit(Domain.locateTetrahedron(xi));
    Domain.boundaryTrianglesOverlapping(lo, hi, s.BoundaryNear);
    const auto& triangles = Domain.boundaryTriangles();
    for (int b : s.BoundaryNear)
    {
      const Triangle& v = triangles[b];
      if ((vertexBeyond(v[0], s) & vertexBeyond(v[1], s) & vertexBeyond(v[2], s)) == 0)
      {
        visit(BoundaryTetrahedron[b]);
      }
    }
    const auto& neighbors = Domain.tetrahedronNeighbors();
    for (std::size_t k = 0; k < found.size(); ++k)
    {
      for (int u : neighbors[found[k]])
      {
        visit(u);
      }
    }
    std::sort(found.begin(), found.end());
  }

  // classify() from the sides of each domain vertex against every bisector,
  // found once per vertex and cell (a vertex is shared by ~6 tetrahedra),
  // for cells of at most 64 bisectors. Outside: some bisector has all four
  // corners strictly beyond it; Inside: no corner is beyond any; the
  // straddled bisectors are those some corner is beyond.
  TetrahedronClass classifyByMasks(int t, Scratch& s) const
  {
    const Tetrahedron& tet = Domain.tetrahedra()[t];
    std::uint64_t beyond[4], on[4];
    for (int k = 0; k < 4; ++k)
    {
      const int w = tet[k];
      beyond[k] = vertexBeyond(w, s);
      on[k] = s.VertexOn[w];
    }
    TetrahedronClass c;
    const std::uint64_t all = beyond[0] & beyond[1] & beyond[2] & beyond[3];
    c.Straddled = beyond[0] | beyond[1] | beyond[2] | beyond[3];
    c.Side = all ? TetrahedronSide::Outside
                 : c.Straddled ? TetrahedronSide::Straddles : TetrahedronSide::Inside;
    c.Flush = false;
    for (const auto& f : TetrahedronFaceVertices)
    {
      c.Flush = c.Flush || (on[f[0]] & on[f[1]] & on[f[2]]) != 0;
    }
    return c;
  }

  // The part of domain tetrahedron t inside the bisectors `straddled` of
  // cell i (bits of s.Bisectors), into s.Piece: the tetrahedron (faces
  // labelled as tetrahedron faces) clipped by them alone — the cell's other
  // bisectors contain it. False when nothing is left.
  bool clipTetrahedron(int i, int t, std::uint64_t straddled, Scratch& s) const
  {
    const Tetrahedron& tet = Domain.tetrahedra()[t];
    const std::vector<Point3>& v = Domain.vertices();
    ConvexPolytope& piece = s.Piece;
    piece.clear();
    for (int k = 0; k < 4; ++k)
    {
      piece.addVertex(v[tet[k]]);
    }
    for (int f = 0; f < 4; ++f)
    {
      piece.addFace(TetrahedronFaceVertices[f], 3, tetrahedronFaceLabel(t, f));
    }
    const std::vector<int>& neighbors = Triangulation.star(i).Neighbors;
    for (; straddled != 0; straddled &= straddled - 1)
    {
      const int k = __builtin_ctzll(straddled);
      const Eigen::Vector4d& b = s.Bisectors[k];
      if (!piece.clip(b.head<3>(), b[3], neighbors[k]))
      {
        return false;
      }
    }
    return true;
  }

  // The part of domain tetrahedron t inside the cell, into s.Piece: the
  // cell clipped by the tetrahedron's face planes. False when empty.
  bool clipCell(int t, Scratch& s) const
  {
    s.Piece = s.Cell;
    for (int f = 0; f < 4; ++f)
    {
      const Eigen::Vector4d& plane = TetrahedronPlanes[t][f];
      if (!s.Piece.clip(plane.head<3>(), plane[3], tetrahedronFaceLabel(t, f)))
      {
        return false;
      }
    }
    return true;
  }

  // The Voronoi cell of site i as a polytope: the dual of its Delaunay star
  // when bounded, else the start shape cut by the neighbours' bisectors.
  void buildCell(int i, bool bounded, Scratch& s) const
  {
    ConvexPolytope& cell = s.Cell;
    const Delaunay3D& dt = Triangulation;
    const Eigen::Vector3d xi = site(i);
    if (bounded)
    {
      cell.clear();
      if (s.LocalStamp.size() < Circumcentres.size() || ++s.Stamp == 0)
      {
        s.LocalStamp.assign(Circumcentres.size(), 0);
        s.LocalVertex.resize(Circumcentres.size());
        s.Stamp = 1;
      }
      const auto local = [&](int c)
      {
        if (s.LocalStamp[c] != s.Stamp)
        {
          s.LocalStamp[c] = s.Stamp;
          s.LocalVertex[c] = cell.addVertex(Circumcentres[c]);
        }
        return s.LocalVertex[c];
      };
      const Delaunay3D::SiteStar& star = dt.star(i);
      for (std::size_t e = 0; e < star.Neighbors.size(); ++e)
      {
        s.Face.clear();
        for (int r = star.RingOffsets[e]; r < star.RingOffsets[e + 1]; ++r)
        {
          s.Face.push_back(local(star.RingCells[r]));
        }
        cell.addFace(s.Face.data(), static_cast<int>(s.Face.size()), star.Neighbors[e]);
      }
      return;
    }
    if (ConvexMode)
    {
      cell = DomainPolytope;
    }
    else
    {
      const Eigen::Vector3d margin = Eigen::Vector3d::Constant(0.01 * Scale);
      cell.setBox(Domain.lowerCorner() - margin, Domain.upperCorner() + margin, -1);
    }
    for (int j : dt.star(i).Neighbors)
    {
      if (cell.empty())
      {
        break;
      }
      const Eigen::Vector3d xj = site(j), n = xj - xi;
      cell.clip(n, n.dot(0.5 * (xi + xj)), j);
    }
  }

  // Computes cell i: moments into the per-site arrays, Hessian blocks into
  // SiteTriplets[i] when asked, pieces into `sink` when given.
  void computeSite(int i, Scratch& s, bool hessian, PieceSink* sink)
  {
    const Delaunay3D& dt = Triangulation;
    const Eigen::Vector3d xi = site(i);
    CellMoments m;
    Eigen::Matrix3d hii = Eigen::Matrix3d::Zero();
    std::vector<Triplet> ignored;
    std::vector<Triplet>& triplets = hessian ? SiteTriplets[i] : ignored;
    triplets.clear();

    const Delaunay3D::SiteStar& star = dt.star(i);
    bool bounded = dt.dimension() == 3;
    Eigen::Vector3d lo = xi, hi = xi;
    std::uint64_t beyond = 0; // convex mode: the face planes the cell may cross
    for (std::size_t e = 0; e < star.Neighbors.size() && bounded; ++e)
    {
      if (star.RingOffsets[e + 1] - star.RingOffsets[e] < 3)
      {
        bounded = false;
      }
      for (int r = star.RingOffsets[e]; r < star.RingOffsets[e + 1]; ++r)
      {
        const int c = star.RingCells[r];
        if (c < 0)
        {
          bounded = false;
          break;
        }
        if (ConvexMode)
        {
          beyond |= CircumcentreBeyond[c];
        }
        else
        {
          lo = lo.cwiseMin(Circumcentres[c]);
          hi = hi.cwiseMax(Circumcentres[c]);
        }
      }
    }
    bool interior = false;
    if (bounded)
    {
      if (ConvexMode)
      {
        interior = beyond == 0;
      }
      else if (Rho.kind() != Density::Kind::PiecewiseLinear)
      {
        const Eigen::Vector3d margin = Eigen::Vector3d::Constant(1e-9 * Scale);
        interior = !Domain.boundaryMayMeet(lo - margin, hi + margin) && Domain.contains(xi);
      }
    }
    Interior[i] = interior;

    const auto emit = [&](const ConvexPolytope& p, int tet)
    {
      CellMoments pieceMoments;
      addPiece(p, i, tet, pieceMoments, hessian, hii, triplets);
      m += pieceMoments;
      if (sink)
      {
        sink->Pieces.push_back(makePiece(p, i, pieceMoments));
      }
    };

    if (interior && !sink)
    {
      // Cone decomposition from the site over the dual faces. For constant
      // rho the fan's corners relative to x_i are formed once per corner
      // (the same values addTetrahedron(x_i, a, b, c, x_i) forms per tet).
      const bool constant = Rho.kind() == Density::Kind::Constant;
      const double rho = constant ? Rho.constantValue() : 0.0;
      const Eigen::Vector3d origin = Eigen::Vector3d::Zero();
      for (std::size_t e = 0; e < star.Neighbors.size(); ++e)
      {
        const int j = star.Neighbors[e];
        const int begin = star.RingOffsets[e], end = star.RingOffsets[e + 1];
        const Eigen::Vector3d& a = Circumcentres[star.RingCells[begin]];
        const Eigen::Vector3d ua = a - xi;
        Eigen::Vector3d ub = Circumcentres[star.RingCells[begin + 1]] - xi;
        for (int r = begin + 1; r + 1 < end; ++r)
        {
          const Eigen::Vector3d& b = Circumcentres[star.RingCells[r]];
          const Eigen::Vector3d& c = Circumcentres[star.RingCells[r + 1]];
          if (constant)
          {
            const Eigen::Vector3d uc = c - xi;
            addConstantDensityTetrahedron(
              origin, ua, ub, uc, std::abs(ua.cross(ub).dot(uc) / 6.0), rho, m);
            ub = uc;
          }
          else
          {
            addTetrahedron(xi, a, b, c, xi, -1, m);
          }
          if (hessian)
          {
            addFaceTriangle(a, b, c, i, j, -1, hii, triplets);
          }
        }
      }
    }
    else
    {
      buildCell(i, bounded, s);
      if (!s.Cell.empty())
      {
        if (interior || (ConvexMode && !bounded))
        {
          emit(s.Cell, -1);
        }
        else if (ConvexMode)
        {
          // Only the planes some vertex may cross: every vertex lies inside
          // the others by 1e-10 of the domain's size, and so do the cut
          // vertices (convex combinations, up to rounding), so clipping by
          // them would change nothing.
          const auto& facePlanes = Domain.facePlanes();
          for (std::size_t p = 0; p < facePlanes.size(); ++p)
          {
            if (p < 64 && !(beyond >> p & 1))
            {
              continue;
            }
            if (!s.Cell.clip(facePlanes[p].Normal, facePlanes[p].Offset, -1))
            {
              break;
            }
          }
          if (!s.Cell.empty())
          {
            emit(s.Cell, -1);
          }
        }
        else
        {
          s.Cell.bounds(lo, hi);
          s.Pieces.clear();
          bisectorsOf(i, s.Bisectors);
          const bool masks = s.Bisectors.size() <= 64;
          if (masks)
          {
            beginVertexMasks(s);
          }
          if (masks && WalkTetrahedra)
          {
            reachTetrahedra(xi, lo, hi, s);
          }
          else
          {
            Domain.tetrahedraOverlapping(lo, hi, s.Tetrahedra);
          }
          const Tetrahedron* tets = Domain.tetrahedra().data();
          const std::vector<Point3>& v = Domain.vertices();
          for (int t : s.Tetrahedra)
          {
            // Most tetrahedra of a fine mesh lie wholly inside the cell or
            // outside it: integrated whole or skipped, not clipped. One
            // that straddles it is clipped by the bisectors it straddles
            // (a few planes on a tetrahedron, not four on the whole cell).
            // A face lying exactly in a bisector plane keeps the cell's
            // face there (its label, the Hessian's face integral): such a
            // tetrahedron is cut from the cell.
            const TetrahedronClass c = masks
              ? classifyByMasks(t, s)
              : fallbackClass(classify(t, s.Bisectors));
            if (c.Side == TetrahedronSide::Outside)
            {
              continue;
            }
            CellMoments moments;
            if (c.Side == TetrahedronSide::Inside && !sink && !(c.Flush && hessian))
            {
              const Tetrahedron& tet = tets[t];
              addTetrahedron(v[tet[0]], v[tet[1]], v[tet[2]], v[tet[3]], xi, t, moments);
              m += moments;
            }
            else
            {
              // The output polyhedra are cut from the cell as before: the
              // merge's tolerances were chosen for those vertices.
              const bool nonEmpty =
                c.Flush || sink ? clipCell(t, s) : clipTetrahedron(i, t, c.Straddled, s);
              if (!nonEmpty)
              {
                continue;
              }
              addPiece(s.Piece, i, t, moments, hessian, hii, triplets);
              m += moments;
            }
            if (sink)
            {
              CellPiece3D piece;
              piece.Moments = moments;
              piece.Shape = s.Piece;
              piece.Volume = s.Piece.volume();
              piece.Tetrahedra.push_back(t);
              s.Pieces.push_back(std::move(piece));
            }
          }
          if (sink)
          {
            // Output only: one polyhedron per convex union of pieces.
            const auto integrate = [&](const ConvexPolytope& part, int t)
            {
              CellMoments moments;
              Eigen::Matrix3d unused;
              std::vector<Triplet> none;
              addPiece(part, i, t, moments, false, unused, none);
              return moments;
            };
            mergeCellPieces(s.Cell,
              TetrahedronFaces{ TetrahedronPlanes, Domain.tetrahedronNeighbors() }, Scale,
              integrate, s.Pieces);
            for (CellPiece3D& piece : s.Pieces)
            {
              sink->Pieces.push_back(makePiece(piece.Shape, i, piece.Moments));
              sink->Pieces.back().Tetrahedra = std::move(piece.Tetrahedra);
            }
          }
        }
      }
    }

    Masses[i] = m.Mass;
    FirstMoments.segment<3>(3 * i) = m.FirstMoment;
    Energies[i] = m.SecondMoment;
    if (hessian)
    {
      hii += 2.0 * m.Mass * Eigen::Matrix3d::Identity();
      for (int k = 0; k < 3; ++k)
      {
        for (int l = 0; l < 3; ++l)
        {
          triplets.emplace_back(3 * i + k, 3 * i + l, hii(k, l));
        }
      }
    }
  }

  // A piece as an output polyhedron: vertices closer than 1e-9 of the
  // domain's diameter welded (co-spherical sites give several Delaunay cells
  // with one circumcentre, so a cell can repeat a vertex up to rounding, and
  // planes that differ by rounding, e.g. of a float surface, leave edges of
  // that length, which VTK's cell checks trip over), faces left with fewer
  // than 3 vertices dropped, faces oriented outward; labels of tetrahedron
  // faces become -1.
  CellPiece makePiece(const ConvexPolytope& p, int i, const CellMoments& m) const
  {
    CellPiece piece;
    piece.Site = i;
    const int nv = p.numberOfVertices();
    const double weld = 1e-9 * Scale;
    std::vector<int> index(nv, -1);
    for (int v = 0; v < nv; ++v)
    {
      for (int w = 0; w < v && index[v] < 0; ++w)
      {
        if (index[w] >= 0 && (p.vertex(v) - p.vertex(w)).lpNorm<Eigen::Infinity>() <= weld)
        {
          index[v] = index[w];
        }
      }
      if (index[v] < 0)
      {
        index[v] = static_cast<int>(piece.Vertices.size());
        piece.Vertices.push_back(p.vertex(v));
      }
    }
    std::vector<int> used(piece.Vertices.size(), 0);
    for (int f = 0; f < p.numberOfFaces(); ++f)
    {
      std::vector<int> face;
      for (int k = p.faceBegin(f); k < p.faceEnd(f); ++k)
      {
        const int v = index[p.faceVertex(k)];
        if (face.empty() || face.back() != v)
        {
          face.push_back(v);
        }
      }
      while (face.size() > 1 && face.back() == face.front())
      {
        face.pop_back();
      }
      if (face.size() < 3)
      {
        continue;
      }
      for (int v : face)
      {
        used[v] = 1;
      }
      piece.Faces.push_back(std::move(face));
      piece.FaceNeighbors.push_back(std::max(p.faceLabel(f), -1));
    }
    // Keep the vertices some face uses, in order.
    std::vector<int> compact(piece.Vertices.size(), -1);
    std::vector<Point3> vertices;
    for (std::size_t v = 0; v < piece.Vertices.size(); ++v)
    {
      if (used[v])
      {
        compact[v] = static_cast<int>(vertices.size());
        vertices.push_back(piece.Vertices[v]);
      }
    }
    piece.Vertices = std::move(vertices);
    for (std::vector<int>& face : piece.Faces)
    {
      for (int& v : face)
      {
        v = compact[v];
      }
    }
    orientOutward(piece.Vertices, piece.Faces);
    piece.Mass = m.Mass;
    piece.Centroid = m.Mass > 0.0 ? Eigen::Vector3d(site(i) + m.FirstMoment / m.Mass) : site(i);
    piece.Energy = m.SecondMoment;
    return piece;
  }

  void run(bool hessian, PieceSink* sink)
  {
    const int n = static_cast<int>(Sites.size() / 3);
    const auto& cells = Triangulation.cells();
    Circumcentres.resize(cells.size());
    CircumcentreBeyond.assign(cells.size(), 0);
    const std::size_t planes = Domain.facePlanes().size();
    const double margin = 1e-10 * Scale;
    const auto circumcentres = [&](std::size_t begin, std::size_t end)
    {
      for (std::size_t c = begin; c < end; ++c)
      {
        const auto& v = cells[c];
        if (v[0] < 0)
        {
          continue; // an infinite cell or an unused number
        }
        Circumcentres[c] = circumcentre(site(v[0]), site(v[1]), site(v[2]), site(v[3]));
        if (ConvexMode)
        {
          const auto& facePlanes = Domain.facePlanes();
          std::uint64_t beyond = Circumcentres[c].allFinite() ? 0 : ~std::uint64_t(0);
          for (std::size_t p = 0; p < planes; ++p)
          {
            if (!(facePlanes[p].Normal.dot(Circumcentres[c]) <= facePlanes[p].Offset - margin))
            {
              beyond |= p < 64 ? std::uint64_t(1) << p : ~std::uint64_t(0);
            }
          }
          CircumcentreBeyond[c] = beyond;
        }
      }
    };
    if (sink)
    {
      circumcentres(0, cells.size());
    }
    else
    {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, cells.size(), 4096),
        [&](const tbb::blocked_range<std::size_t>& r) { circumcentres(r.begin(), r.end()); });
    }
    Masses.resize(n);
    FirstMoments.resize(3 * n);
    Energies.resize(n);
    Interior.assign(n, 0);
    if (hessian)
    {
      SiteTriplets.resize(n);
    }
    if (sink || (Rho.kind() == Density::Kind::Function && !Rho.threadSafe()))
    {
      Scratch& s = Scratches.local();
      for (int i = 0; i < n; ++i)
      {
        computeSite(i, s, hessian, sink);
      }
    }
    else
    {
      orderSites();
      tbb::parallel_for(tbb::blocked_range<int>(0, n, 16),
        [&](const tbb::blocked_range<int>& range)
        {
          Scratch& s = Scratches.local();
          for (int k = range.begin(); k < range.end(); ++k)
          {
            computeSite(SiteOrder[k], s, hessian, nullptr);
          }
        });
    }
  }

  // The order in which the cells are computed: the sites sorted along a
  // Morton (Z-order) curve of a 1024^3 grid over the domain's box, so that
  // cells computed one after the other share most of their Voronoi
  // vertices and find them in cache (a circumcentre is read by the 4 cells
  // of its Delaunay cell; in index order those come at random times, and
  // at 10^5 sites the circumcentres, 16 MB, fit in no cache). Results do
  // not depend on the order (each cell writes its own slot; sums run in
  // site order). Renewed after a rebuild: in between, sites move little.
  void orderSites()
  {
    const int n = static_cast<int>(Sites.size() / 3);
    const long long builds = Triangulation.statistics().Builds;
    if (static_cast<int>(SiteOrder.size()) == n && OrderedAtBuild == builds)
    {
      return;
    }
    OrderedAtBuild = builds;
    // Spreads the 10 low bits of v to every third bit.
    const auto spread = [](std::uint64_t v)
    {
      v &= 0x3ff;
      v = (v | v << 16) & 0x30000ff;
      v = (v | v << 8) & 0x300f00f;
      v = (v | v << 4) & 0x30c30c3;
      v = (v | v << 2) & 0x9249249;
      return v;
    };
    const Eigen::Vector3d lo = Domain.lowerCorner();
    const Eigen::Vector3d scale =
      (1023.0 / (Domain.upperCorner() - lo).array().max(1e-300)).matrix();
    std::vector<std::uint64_t> keys(n);
    for (int i = 0; i < n; ++i)
    {
      std::uint64_t code = 0;
      for (int k = 0; k < 3; ++k)
      {
        const double g = std::clamp((Sites[3 * i + k] - lo[k]) * scale[k], 0.0, 1023.0);
        code |= spread(static_cast<std::uint64_t>(g)) << k;
      }
      keys[i] = code << 32 | static_cast<std::uint32_t>(i);
    }
    std::sort(keys.begin(), keys.end());
    SiteOrder.resize(n);
    for (int i = 0; i < n; ++i)
    {
      SiteOrder[i] = static_cast<int>(keys[i] & 0xffffffffu);
    }
  }
};

RestrictedVoronoi3D::RestrictedVoronoi3D(const PolyhedronDomain& domain, const Density& density)
  : Internals(std::make_unique<Impl>(domain, density))
{
}

RestrictedVoronoi3D::~RestrictedVoronoi3D() = default;

void RestrictedVoronoi3D::compute(const Eigen::VectorXd& sites, bool withHessian)
{
  Impl& d = *Internals;
  // Which path (header): clipping while the triangulation would be
  // rebuilt, the triangulation while it can be kept or repaired.
  const bool settled = d.Clipper &&
    d.Clipper->statistics().ChangedCells <= Impl::SettledFraction * static_cast<double>(sites.size() / 3);
  const bool clip =
    !withHessian && d.Clipper && d.NeighborClipping && (d.ClipCountdown > 0 || !settled);
  if (clip && d.Clipper->compute(sites, d.Masses, d.FirstMoments, d.Energies))
  {
    --d.ClipCountdown;
    d.Sites = sites;
    d.TriangulationCurrent = false;
    d.Interior.clear();
  }
  else
  {
    // A try is two evaluations: the first brings the triangulation from
    // older sites up to date (mostly a rebuild), the second tells.
    const bool tells = d.TriangulationCurrent;
    const Delaunay3D::Update update = d.Triangulation.update(sites);
    if (tells && update == Delaunay3D::Update::Built)
    {
      d.ClipBackoff = std::min(2 * d.ClipBackoff, 64);
      d.ClipCountdown = d.ClipBackoff;
    }
    else if (tells)
    {
      d.ClipBackoff = 1;
    }
    d.TriangulationCurrent = true;
    d.Sites = sites;
    d.run(withHessian, nullptr);
  }
  const Eigen::Index n = sites.size() / 3;
  d.Centroids.resize(3 * n);
  d.Energy = 0.0;
  for (Eigen::Index i = 0; i < n; ++i)
  {
    d.Energy += d.Energies[i];
    d.Centroids.segment<3>(3 * i) = d.Masses[i] > 0.0
      ? Eigen::Vector3d(sites.segment<3>(3 * i) + d.FirstMoments.segment<3>(3 * i) / d.Masses[i])
      : Eigen::Vector3d(sites.segment<3>(3 * i));
  }
  if (!std::isfinite(d.Energy))
  {
    throw NumericalError("the CVT energy is not finite");
  }
  if (withHessian)
  {
    std::size_t total = 0;
    for (const auto& t : d.SiteTriplets)
    {
      total += t.size();
    }
    std::vector<Triplet> all;
    all.reserve(total);
    for (const auto& t : d.SiteTriplets)
    {
      all.insert(all.end(), t.begin(), t.end());
    }
    d.Hessian.resize(3 * n, 3 * n);
    d.Hessian.setFromTriplets(all.begin(), all.end());
  }
}

Eigen::Index RestrictedVoronoi3D::numberOfSites() const
{
  return Internals->Sites.size() / 3;
}
double RestrictedVoronoi3D::energy() const
{
  return Internals->Energy;
}
const Eigen::VectorXd& RestrictedVoronoi3D::masses() const
{
  return Internals->Masses;
}
const Eigen::VectorXd& RestrictedVoronoi3D::centroids() const
{
  return Internals->Centroids;
}
const Eigen::VectorXd& RestrictedVoronoi3D::energies() const
{
  return Internals->Energies;
}
void RestrictedVoronoi3D::gradient(Eigen::VectorXd& g) const
{
  g = -2.0 * Internals->FirstMoments;
}
const Eigen::SparseMatrix<double>& RestrictedVoronoi3D::hessian() const
{
  return Internals->Hessian;
}

void RestrictedVoronoi3D::compute(const Eigen::VectorXd& sites, Eigen::SparseMatrix<double>& hessian)
{
  compute(sites, true);
  hessian.swap(Internals->Hessian);
  Internals->Hessian.resize(0, 0);
}

std::vector<RestrictedVoronoi3D::CellPiece> RestrictedVoronoi3D::cellPieces() const
{
  // Recomputes the cells with the same code, collecting their geometry
  // (the per-site results are identical, so overwriting them is harmless).
  Impl& d = *Internals;
  d.ensureTriangulation();
  PieceSink sink;
  const Eigen::VectorXd masses = d.Masses, first = d.FirstMoments, energies = d.Energies;
  d.run(false, &sink);
  d.Masses = masses;
  d.FirstMoments = first;
  d.Energies = energies;
  return std::move(sink.Pieces);
}

std::vector<std::vector<int>> RestrictedVoronoi3D::neighbors() const
{
  Internals->ensureTriangulation();
  const Delaunay3D& dt = Internals->Triangulation;
  std::vector<std::vector<int>> result(dt.numberOfSites());
  for (Eigen::Index i = 0; i < dt.numberOfSites(); ++i)
  {
    result[i] = dt.star(i).Neighbors; // ascending
  }
  return result;
}

RestrictedVoronoi3D::Statistics RestrictedVoronoi3D::statistics() const
{
  const Impl& d = *Internals;
  Statistics s;
  s.Builds = d.Triangulation.statistics().Builds;
  s.Kept = d.Triangulation.statistics().Kept;
  s.Repairs = d.Triangulation.statistics().Repairs;
  for (char interior : d.Interior)
  {
    s.InteriorCells += interior != 0;
  }
  s.ClippedCells = static_cast<long long>(d.Interior.size()) - s.InteriorCells;
  if (d.Clipper)
  {
    s.NeighborClipped = d.Clipper->statistics().Evaluations - d.Clipper->statistics().Failures;
    s.ClipFailures = d.Clipper->statistics().Failures;
  }
  return s;
}

void RestrictedVoronoi3D::setNeighborClipping(bool on)
{
  Internals->NeighborClipping = on;
}

bool RestrictedVoronoi3D::neighborClipping() const
{
  return Internals->NeighborClipping;
}

} // namespace cvt
