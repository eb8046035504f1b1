// The Voronoi diagram of 3D sites restricted to a triangle-mesh surface.
//
// For sites x_1..x_n, cell i is Omega_i = {x in S : |x - x_i| <= |x - x_j|
// for all j} (paper §6.1, Euclidean distance in space: Du et al.'s
// constrained CVT). It is computed exactly, by face splitting (paper §6.2,
// Yan et al. 2009): the piece of cell i on mesh triangle t is t clipped by
// the bisector planes of i and its neighbours, a convex polygon. The pieces
// of one triangle are found by a flood from the sites nearest to its
// corners over the bisector edges of the pieces found so far: the pieces
// cover the triangle and adjacent pieces share an edge, so this finds every
// piece, and the cost is linear in (triangles + pieces). A cell can have
// several pieces, also far apart (both sides of a thin plate); all count.
//
// The neighbours come from SiteNeighborhoods: every site within a
// guaranteed radius of x_i, by distance. Clipping stops at the first
// neighbour farther than twice the polygon's radius around x_i (the
// security radius: no farther bisector can cut), and the result is exact
// when the list reaches that far; when it does not, the lists are rebuilt
// with the reach the cells showed and the blocks of triangles where that
// showed are computed again (the others' pieces stand). The
// cells are the same as with the 3D Delaunay neighbours (the bisectors
// that cut are Delaunay neighbours' in any case), without the cost of
// keeping a 3D Delaunay triangulation of surface samples, whose sliver
// tetrahedra flip at every move (BENCHMARKS.md).
//
// Per site: mass m_i = \int rho, centroid c_i (in space: off the surface
// where the surface curves), energy F_i = \int rho |x - x_i|^2, area, and
// the triangle the site lies on (for its normal). Closed forms for constant
// and piecewise-linear rho (values at the mesh vertices), a degree-5
// quadrature for a density function.
//
// The nearest site of each mesh vertex seeds the flood. It is found by a
// greedy walk over the neighbour lists (a site s that is not nearest to q
// has a listed neighbour nearer to q whenever its list reaches 2|q - x_s|),
// started from the previous evaluation's answer, so it costs O(1) per
// vertex near convergence; a seed whose piece turns out empty only widens
// the flood.
//
// Triangles are processed in parallel (TBB) in fixed blocks whose results
// are summed in triangle order: the results do not depend on the number of
// threads. Inside, the sites are numbered by place (a Morton order taken at
// the first evaluation), so that the lists and positions one triangle's
// flood reads lie together in memory; every result is in the caller's
// numbering.
//
// On request, the pieces themselves (output polygons) and the RVD vertices
// where three cells meet inside a triangle — each gives one triangle
// (i, j, k) of the restricted Delaunay triangulation, ordered
// counter-clockwise around the face normal — are kept.
//
// A cell is convex in space, but its trace on the surface need not be
// connected: where the surface comes back within about a cell size of
// itself (both sheets of a wall thinner than the spacing), a site's cell
// reaches through to the other sheet. Its stray component there would
// make triangles joining the sites of both sheets (non-manifold edges,
// triples in both orientations). With the dual triangles, the cells'
// connected components are therefore found (pieces of one cell joined
// across the mesh edges they share) and, as in Yan, Lévy et al. 2009
// (remeshing by the exact RVD) and Geogram's RVD, only the component
// holding the site is the site's in the triangulation. A stray component,
// with the strays of other cells it borders, goes to the sites whose own
// components border it, each point to the nearest of these (the diagram
// of one sheet's sites, the other sheet's left out), and the RVD vertices
// of that partition replace the stray's (strayComponents() lists the
// components). The energy and its gradient are those of the whole cells,
// all components: the constrained CVT energy of Du et al. is continuous in
// the sites, an energy of the own components would jump where a component
// detaches. Where every cell is connected (the usual case, checked in one
// linear pass) the triples are the same as without this.
#ifndef CVT_VORONOI_RESTRICTEDVORONOISURFACE_H
#define CVT_VORONOI_RESTRICTEDVORONOISURFACE_H

#include "Density/Density.h"
#include "Domain/SurfaceDomain.h"

#include <array>
#include <memory>
#include <vector>

namespace cvt
{

class RestrictedVoronoiSurface
{
public:
  RestrictedVoronoiSurface(const SurfaceDomain& domain, const Density& density);
  ~RestrictedVoronoiSurface();
  RestrictedVoronoiSurface(const RestrictedVoronoiSurface&) = delete;
  RestrictedVoronoiSurface& operator=(const RestrictedVoronoiSurface&) = delete;

  /// What compute() keeps beyond the per-site sums.
  struct Request
  {
    bool Pieces = false;        ///< the piece polygons (cellPieces())
    bool DualTriangles = false; ///< RVD vertices where three cells meet (dualTriangles())
  };

  /// Computes the diagram of `sites` (stacked x_0, y_0, z_0, x_1, ...).
  /// Sites need not lie on the surface. Throws InvalidSitesError for an
  /// empty, mis-sized, non-finite or coincident set of sites.
  void compute(const Eigen::VectorXd& sites, const Request& request);
  void compute(const Eigen::VectorXd& sites) { compute(sites, Request()); }

  Eigen::Index numberOfSites() const;

  /// Results of the last compute().
  double energy() const;
  const Eigen::VectorXd& masses() const;
  /// c_i stacked like the sites; a site with an empty cell gets its own position.
  const Eigen::VectorXd& centroids() const;
  const Eigen::VectorXd& energies() const;
  /// Unweighted area of each cell.
  const Eigen::VectorXd& areas() const;
  /// dF/dx_i = 2 m_i (x_i - c_i), unconstrained (in space).
  void gradient(Eigen::VectorXd& g) const;
  /// The triangle nearest to each site among those its cell meets (the one
  /// it lies on, for a site on the surface); -1 for an empty cell.
  const std::vector<int>& siteFaces() const;

  /// The smallest index of the boundary loops each cell reaches (its
  /// pieces have an edge on the surface's boundary), or -1.
  const std::vector<int>& boundaryContacts() const;

  /// One piece: cell Site restricted to triangle Face, a convex polygon
  /// counter-clockwise around the face normal.
  struct CellPiece
  {
    int Site = -1;
    int Face = -1;
    std::vector<Point3> Vertices;
    double Mass = 0.0;
    Point3 Centroid = Point3::Zero();
    double Energy = 0.0;
  };
  /// The pieces of the last compute(sites, {Pieces = true}), by face.
  const std::vector<CellPiece>& cellPieces() const;

  /// Restricted Delaunay triangles of the last compute(sites,
  /// {DualTriangles = true}): one per distinct RVD vertex where cells i, j, k
  /// meet inside a triangle, (i, j, k) counter-clockwise around that
  /// triangle's normal, rotated so that the smallest index comes first;
  /// sorted, without repetitions.
  const std::vector<std::array<int, 3>>& dualTriangles() const;

  /// A connected component of cell Site that does not hold the site, in
  /// the last compute(sites, {DualTriangles = true}); Owner is the
  /// neighbour that got most of its area in dualTriangles() (-1: none, its
  /// triples were dropped). Ordered by their first piece's face.
  struct StrayComponent
  {
    int Site = -1;
    int Owner = -1;
    double Area = 0.0;
    double Mass = 0.0;
    Point3 Centroid = Point3::Zero(); ///< in space, of rho on the component
  };
  const std::vector<StrayComponent>& strayComponents() const;

  struct Statistics
  {
    long long Evaluations = 0;
    long long Pieces = 0;           ///< in the last compute()
    long long WideSearches = 0;     ///< triangles whose flood needed extra seeds (all computes)
    long long IncompleteTriangles = 0; ///< triangles not covered even then (all computes)
    long long ListRebuilds = 0;     ///< times neighbour lists were (re)built (all computes)
    long long ListsBuilt = 0;       ///< site lists built, summed over those times
    long long ListEntries = 0;      ///< entries of all lists, last compute
    long long ShortListPasses = 0;  ///< computes repeated after a list fell short
    /// With the dual triangles (last compute): cells of several connected
    /// components, and the components not holding their site.
    long long SitesWithSeveralComponents = 0;
    long long StrayComponents = 0;
  };
  const Statistics& statistics() const;

private:
  struct Impl;
  std::unique_ptr<Impl> Internals;
};

} // namespace cvt

#endif
