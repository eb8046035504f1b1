// The Voronoi diagram of planar sites restricted to a polygonal domain.
//
// For sites x_1..x_n, cell i is Omega_i = {x in Omega : |x - x_i| <= |x - x_j|
// for all j}. Each Voronoi cell (dual of the CGAL Delaunay triangulation,
// exact predicates) is intersected with the convex parts of the domain; in a
// non-convex domain a cell can fall apart into several pieces and all count.
// Per site we integrate the mass m_i = \int rho, the first moment and the
// energy F_i = \int rho |x - x_i|^2 — in closed form for constant and
// piecewise-linear rho, by quadrature for a density function.
//
// The triangulation is kept between calls: when the sites moved little it is
// repaired by Lawson flips (exact in-circle tests) instead of rebuilt, which
// is what makes an evaluation cheaper than a Delaunay construction.
// Cells are clipped in parallel (TBB); sums run in site order, so results do
// not depend on the number of threads.
#ifndef CVT_VORONOI_RESTRICTEDVORONOI2D_H
#define CVT_VORONOI_RESTRICTEDVORONOI2D_H

#include "Density/Density.h"
#include "Domain/PolygonDomain.h"

#include <Eigen/SparseCore>

#include <memory>
#include <vector>

namespace cvt
{

class RestrictedVoronoi2D
{
public:
  RestrictedVoronoi2D(const PolygonDomain& domain, const Density& density);
  ~RestrictedVoronoi2D();

  /// Computes the diagram of `sites` (stacked x_0, y_0, x_1, ...). Throws
  /// InvalidSitesError for non-finite or coincident sites.
  void compute(const Eigen::VectorXd& sites, bool withHessian = false);
  /// As compute(sites, true), but the exact Hessian is assembled into
  /// `hessian` (its storage reused) instead of the diagram's own matrix,
  /// which is left empty: an objective hands the Hessian to its caller with
  /// no copy and no second buffer.
  void compute(const Eigen::VectorXd& sites, Eigen::SparseMatrix<double>& hessian);

  Eigen::Index numberOfSites() const;

  /// Results of the last compute().
  double energy() const;
  const Eigen::VectorXd& masses() const;
  /// c_i; a site with an empty cell (m_i = 0) gets its own position.
  const Eigen::VectorXd& centroids() const;
  const Eigen::VectorXd& energies() const;
  /// dF/dx_i = 2 m_i (x_i - c_i).
  void gradient(Eigen::VectorXd& g) const;
  /// Exact Hessian (paper §4.3); valid after compute(sites, true).
  const Eigen::SparseMatrix<double>& hessian() const;

  /// One connected piece of a cell: Omega_i ∩ (a component of Omega ∩ Vor_i).
  struct CellPiece
  {
    int Site = -1;
    std::vector<Point2> Vertices; ///< counter-clockwise
    double Mass = 0.0;
    Point2 Centroid = Point2::Zero();
    double Energy = 0.0;
  };

  /// The pieces of every cell of the last compute(), each a simple polygon
  /// (cells split only by the domain's internal partition are merged back).
  std::vector<CellPiece> cellPieces() const;

  /// Delaunay neighbours of each site (for the Hessian sparsity pattern).
  std::vector<std::vector<int>> neighbors() const;

  /// How the last compute() updated the triangulation.
  struct Statistics
  {
    long long Rebuilds = 0; ///< full Delaunay constructions so far
    long long Repairs = 0;  ///< flip repairs so far
    long long Flips = 0;    ///< edge flips in those repairs
    long long Relocations = 0; ///< sites relocated one by one in repairs
  };
  Statistics statistics() const;

private:
  void computeInto(const Eigen::VectorXd& sites, Eigen::SparseMatrix<double>* hessian);
  struct Impl;
  std::unique_ptr<Impl> Internals;
};

} // namespace cvt

#endif
