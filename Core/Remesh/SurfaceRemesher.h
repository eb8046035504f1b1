// Isotropic surface remeshing by constrained CVT (paper §6): initial sites
// on the surface, the constrained CVT energy minimised by L-BFGS (default)
// or Lloyd, and the restricted Delaunay triangulation of the result.
//
// On an open surface the remesh's boundary must run through sites on the
// boundary: a free site whose cell still reaches the boundary after the
// optimization joins the boundary loop it reaches, and the optimization
// continues (at most 3 rounds of at most 30 iterations), so the boundary
// gets as many sites as the interior spacing calls for. The same holds for
// feature lines (below): a free site whose cell reaches one joins it.
//
// Sharp creases are kept the same way: the interior edges whose normals
// differ by more than FeatureAngle form feature lines
// (Domain/ConstraintCurves.h) with fixed sites at their junctions and ends
// and sites that move along them, so that consecutive sites along a crease
// become mesh edges and no triangle cuts across it. Lines shorter than
// three spacings of the sites are left out (the few sharp edges of a
// coarse mesh of a smooth shape are not creases to keep). A fixed site at a sharp tip that
// the restricted Delaunay triangulation leaves out is put back
// (Remesh/TipInsertion.h).
//
// This is the whole of what vtkCCVTRemesher does, without VTK.
#ifndef CVT_REMESH_SURFACEREMESHER_H
#define CVT_REMESH_SURFACEREMESHER_H

#include "Density/Density.h"
#include "Domain/SurfaceDomain.h"
#include "Optimization/OptimizationResult.h"
#include "Optimization/Optimizer.h"
#include "Optimization/OptimizerFactory.h"
#include "Remesh/RestrictedDelaunaySurface.h"
#include "Sampling/SurfaceSites.h"
#include "Voronoi/RestrictedVoronoiSurface.h"

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace cvt
{

struct SurfaceRemeshParameters
{
  enum class InitialSites
  {
    Random,       ///< NumberOfSites by area x rho, from RandomSeed
    MeshVertices, ///< the mesh vertices (paper §6.3)
    Given         ///< GivenSites, projected on the surface
  };
  InitialSites Initial = InitialSites::Random;
  long long NumberOfSites = 1000;
  std::uint64_t RandomSeed = 0;
  Eigen::VectorXd GivenSites; ///< stacked x, y, z
  /// Vertices with an angle defect of at least this (radians) get a fixed
  /// site: the remesh keeps the surface's spikes and corners (0: none).
  double CornerDefect = 0.0;
  /// Interior edges whose two triangles' normals differ by more than this
  /// (radians, in [0, pi]; 0: none) are feature lines the remesh keeps
  /// (default 45 degrees: sharper than the coarse bunny's 30-degree edges).
  double FeatureAngle = DefaultFeatureAngle;
  static constexpr double DefaultFeatureAngle = M_PI / 4;
  /// Corners and feature lines that would fix more than this fraction of
  /// the sites (and more than MinimumNoisyFixedSites of them) are taken for
  /// noise and left out (SurfaceRemeshResult::NoisyFixedSites says so): a
  /// scanned or marching-cubes surface's staircase has sharp edges and
  /// corners by the thousand (a CT skull at 5000 sites: 1837 lines fixing
  /// 1578 sites), which no remesh at that resolution can follow, and a
  /// remesh mostly of fixed sites is no CVT; a CAD model's creases fix few
  /// (fandisk at 3000 sites: 24). 1 or more keeps them, however many.
  double MaximumFixedSiteFraction = 0.1;
  static constexpr long long MinimumNoisyFixedSites = 64;

  Method TheMethod = Method::LBFGS; ///< Lloyd or LBFGS
  int LBFGSMemory = 7;
  int MaximumIterations = 100;
  /// Stop when |grad F| <= max(GradientTolerance, RelativeGradientTolerance
  /// |grad F(X_0)|): an absolute bound and one relative to the start.
  double GradientTolerance = 0.0;
  double RelativeGradientTolerance = 1e-3;

  bool KeepCells = false; ///< keep the restricted Voronoi cells for output
};

struct SurfaceRemeshResult
{
  SurfaceSites Sites;                  ///< the final sites (the vertices)
  std::vector<Triangle> Triangles;     ///< the remesh, oriented like the input
  RestrictedDelaunaySurface::Report Mesh;
  OptimizationResult Optimization;
  std::string OptimizerName;
  double Energy = 0.0;
  Eigen::VectorXd Masses;   ///< per site
  Eigen::VectorXd Gradient; ///< constrained, per site (stacked)
  std::vector<RestrictedVoronoiSurface::CellPiece> Cells; ///< when KeepCells
  /// Free sites moved onto a boundary loop because their cell reached it
  /// (the boundary sampling was too sparse there).
  long long BoundarySitesAdded = 0;
  /// Free sites moved onto a feature line because their cell reached it.
  long long FeatureSitesAdded = 0;
  /// Fixed sites at sharp tips put into the remesh by splitting the
  /// triangle that capped them (Remesh/TipInsertion.h).
  long long TipsInserted = 0;
  /// Cells of several connected components at the final sites (a wall
  /// thinner than about a spacing: cells reach through it), and their
  /// components not holding the site, given to a neighbour in the remesh
  /// (Voronoi/RestrictedVoronoiSurface.h).
  long long SitesWithSeveralComponents = 0;
  long long StrayCellComponents = 0;
  long long FeatureEdges = 0; ///< interior edges sharper than FeatureAngle
  long long FeatureLines = 0; ///< the polylines they form
  long long FixedSites = 0;   ///< corners, feature line junctions and ends
  /// Corners, junctions and ends left out as noise (see
  /// MaximumFixedSiteFraction), and the feature lines between them; 0 when
  /// they were kept. FeatureEdges, FeatureLines and FixedSites are then 0.
  long long NoisyFixedSites = 0;
  long long NoisyFeatureLines = 0;
};

/// Runs the remeshing. The callback (progress, abort) is called after every
/// iteration. Throws cvt::Error for bad parameters or sites.
SurfaceRemeshResult remeshSurface(const SurfaceDomain& domain, const Density& density,
  const SurfaceRemeshParameters& parameters,
  const Optimizer::IterationCallback& callback = Optimizer::IterationCallback());

} // namespace cvt

#endif
