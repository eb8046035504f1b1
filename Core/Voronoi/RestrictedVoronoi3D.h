// The Voronoi diagram of sites in space restricted to a polyhedral domain.
//
// Cell i is Omega_i = {x in Omega : |x - x_i| <= |x - x_j| for all j}. The
// Voronoi cell is the dual of the Delaunay triangulation (Delaunay3D, kept
// between calls): its vertices are the circumcentres of the incident
// Delaunay cells (computed once per cell per call), its faces the duals of
// the incident Delaunay edges. Then, per site:
//  - interior cells (all Voronoi vertices inside a convex domain, or a cell
//    whose bounding box meets no boundary triangle of a non-convex one) are
//    integrated directly by the cone decomposition from the site: one
//    tetrahedron (x_i, a, b, c) per fan triangle of each face;
//  - other cells are clipped exactly: by the face planes of a convex domain,
//    or against the tetrahedra of a non-convex domain (or of a piecewise-
//    linear density's mesh), all pieces counted. The tetrahedra a cell may
//    meet are found by a walk across tetrahedron faces from the site's
//    tetrahedron and from the boundary triangles near the cell (so every
//    part of a cell that the domain cuts in several is found); each domain
//    vertex is classified once per cell against every bisector (bit
//    masks); a tetrahedron inside the cell is integrated whole, one that
//    straddles it is clipped by the few bisectors it straddles;
//  - unbounded cells (sites on the convex hull of the sites) start from the
//    domain (or its box) cut by the bisectors of the Delaunay neighbours.
// Per site: mass m_i, centroid c_i, energy F_i = \int rho |x - x_i|^2 —
// closed forms for constant and piecewise-linear rho, degree-5 quadrature
// for a density function. With the Hessian (paper §4.3, Iri et al.):
//   d2F/dx_i dx_j = (2 / |x_j - x_i|) \int_{face ij} rho (x_i - x)(x_j - x)^T
//   d2F/dx_i^2    = 2 m_i I - sum_j (2 / |x_j - x_i|) \int_{face ij} rho (x_i - x)(x_i - x)^T
// Cells are computed in parallel (TBB) into per-site slots; sums run in site
// order, so results do not depend on the number of threads.
//
// In a convex domain with constant rho, an evaluation without the Hessian
// can skip the triangulation: each cell clipped from the bisectors of its
// nearest neighbours (ClippedVoronoi3D), which costs the same whether or
// not the combinatorics changed since the last call. (Not with a density
// function: the two paths' quadratures, over different tetrahedra, differ
// by the rule's error, and the energy must not jump when the path
// changes.) The
// triangulation is cheaper where it can be kept or repaired (near
// convergence; at 2000 sites 4-6 ms against about 6 ms, BENCHMARKS.md)
// and dearer where it must be rebuilt (17 ms: every step of an
// optimisation from random sites). So evaluations clip, and try the
// triangulation (two evaluations: one to bring it up to date, one to see
// whether it holds) once the clipped cells' neighbours have settled (at
// most 1 in 1000 cells changed since the evaluation before): while it is
// kept or repaired, it stays; when it must be rebuilt, the next 2, 4, ...
// 64 evaluations clip before the next try. The
// triangulation is also brought up to date when something needs it (the
// Hessian, cellPieces(), neighbors()) or when a clip fails in rounding.
// setNeighborClipping(false) always takes the Delaunay path.
#ifndef CVT_VORONOI_RESTRICTEDVORONOI3D_H
#define CVT_VORONOI_RESTRICTEDVORONOI3D_H

#include "Density/Density.h"
#include "Domain/PolyhedronDomain.h"

#include <Eigen/SparseCore>

#include <memory>
#include <vector>

namespace cvt
{

class RestrictedVoronoi3D
{
public:
  /// Throws InvalidDensityError for a piecewise-linear density on a domain
  /// without user tetrahedra or with the wrong number of values.
  RestrictedVoronoi3D(const PolyhedronDomain& domain, const Density& density);
  ~RestrictedVoronoi3D();

  /// Computes the diagram of `sites` (stacked x_0, y_0, z_0, x_1, ...).
  /// Throws InvalidSitesError for non-finite or coincident sites.
  void compute(const Eigen::VectorXd& sites, bool withHessian = false);
  /// As compute(sites, true), but the exact Hessian ends in `hessian`
  /// (moved there, not copied; the diagram's own matrix is left empty), as
  /// RestrictedVoronoi2D's: an objective hands it to its caller.
  void compute(const Eigen::VectorXd& sites, Eigen::SparseMatrix<double>& hessian);

  Eigen::Index numberOfSites() const;

  /// Results of the last compute().
  double energy() const;
  const Eigen::VectorXd& masses() const;
  /// c_i; a site with an empty cell (m_i = 0) gets its own position.
  const Eigen::VectorXd& centroids() const;
  const Eigen::VectorXd& energies() const;
  /// dF/dx_i = 2 m_i (x_i - c_i) = -2 \int rho (x - x_i).
  void gradient(Eigen::VectorXd& g) const;
  /// Exact Hessian (paper §4.3); valid after compute(sites, true).
  const Eigen::SparseMatrix<double>& hessian() const;

  /// One convex piece of a cell, as an output polyhedron. Faces are
  /// vertex cycles, counter-clockwise seen from outside; FaceNeighbors[f] is
  /// the site across face f, -1 on the domain boundary or an internal
  /// tetrahedron face (a seam, see cellPieces()).
  struct CellPiece
  {
    int Site = -1;
    std::vector<Point3> Vertices;
    std::vector<std::vector<int>> Faces;
    std::vector<int> FaceNeighbors;
    double Mass = 0.0;
    Point3 Centroid = Point3::Zero();
    double Energy = 0.0;
    /// The domain tetrahedra the piece is the union of cell parts in
    /// (ascending); empty when the cell was not clipped by tetrahedra.
    std::vector<int> Tetrahedra;
  };

  /// The pieces of every cell of the last compute(), in site order (every
  /// cell recomputed serially, collecting its geometry: not for concurrent
  /// use with compute()). A cell clipped by the face planes of a convex
  /// domain, or not clipped, is one piece. A cell clipped by tetrahedra
  /// (non-convex domains, piecewise-linear rho) is cut into one convex part
  /// per tetrahedron; these are merged back across internal tetrahedron
  /// faces wherever the union stays convex (MergeCellPieces3D.h), so a
  /// cell ∩ domain that is convex is one piece, and a non-convex one comes
  /// as few convex pieces with seams on internal tetrahedron faces. Vertices
  /// closer than 1e-9 of the domain's diameter are welded.
  std::vector<CellPiece> cellPieces() const;

  /// Delaunay neighbours of each site (the Hessian's sparsity pattern).
  /// After an evaluation by clipping this triangulates the sites first (as
  /// cellPieces() does): not for concurrent use with other calls.
  std::vector<std::vector<int>> neighbors() const;

  /// Whether evaluations without the Hessian in a convex domain clip cells
  /// by nearest neighbours instead of using the triangulation (default on;
  /// off: every evaluation takes the Delaunay path, e.g. to compare them).
  void setNeighborClipping(bool on);
  bool neighborClipping() const;

  struct Statistics
  {
    long long Builds = 0;   ///< full Delaunay constructions so far
    long long Kept = 0;     ///< evaluations that kept the triangulation
    long long Repairs = 0;  ///< evaluations that repaired it
    long long InteriorCells = 0; ///< in the last Delaunay-path compute(): cells not clipped
    long long ClippedCells = 0;  ///< in the last Delaunay-path compute(): cells clipped
    long long NeighborClipped = 0; ///< evaluations by nearest-neighbour clipping
    long long ClipFailures = 0;    ///< of those, redone by the Delaunay path
  };
  Statistics statistics() const;

private:
  struct Impl;
  std::unique_ptr<Impl> Internals;
};

} // namespace cvt

#endif
