// Delaunay triangulation of planar sites, kept alive across evaluations.
//
// CGAL's Delaunay_triangulation_2 on the Epick kernel (exact predicates).
// Four far "frame" vertices enclose every site, so each site's Voronoi cell is
// a bounded convex polygon and the convex hull never changes while sites move
// inside the frame; the frame is far enough that no frame vertex is ever the
// nearest to a point of the domain (see update()).
//
// update() first tries to repair the previous triangulation: move the
// vertices and check exactly that every triangle is still positively
// oriented; sites whose move inverts a triangle are held back at their old
// position. Lawson flips with the exact in-circle test then restore the
// Delaunay property (they terminate: each flip strictly decreases the lifted
// volume), and the held-back sites are relocated one by one (CGAL's
// move_if_no_collision). Only when many sites conflict (early iterations with
// long steps) does it rebuild from scratch (spatially sorted insertion).
// Near convergence sites move little and repair costs a fraction of a rebuild
// (DESIGN.md: 1.2 ms for 2000 sites from scratch).
#ifndef CVT_DELAUNAY_DELAUNAY2D_H
#define CVT_DELAUNAY_DELAUNAY2D_H

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace cvt
{

class Delaunay2D
{
public:
  Delaunay2D();
  ~Delaunay2D();
  Delaunay2D(const Delaunay2D&) = delete;
  Delaunay2D& operator=(const Delaunay2D&) = delete;

  /// Triangulates `sites` (stacked x0, y0, x1, ...). `lower`/`upper` bound
  /// the region where cells are needed (the domain's bounding box); the frame
  /// is placed around it and the sites. Throws InvalidSitesError for
  /// non-finite or coincident sites.
  void update(const Eigen::VectorXd& sites, const Eigen::Vector2d& lower,
    const Eigen::Vector2d& upper);

  int numberOfSites() const;

  /// The Voronoi cell of site i as a counter-clockwise convex polygon:
  /// vertices[k] are circumcentres of the incident triangles; the edge from
  /// vertices[k] to vertices[k+1] separates i from site neighbors[k]
  /// (-1 for a frame vertex). Co-circular sites give repeated vertices.
  void voronoiCell(int i, std::vector<Eigen::Vector2d>& vertices,
    std::vector<int>& neighbors) const;

  /// The sites in the triangulation's memory order (spatially sorted at the
  /// last rebuild): visiting cells in this order keeps memory access local.
  const std::vector<int>& spatialOrder() const;

  /// Delaunay neighbours of site i (frame vertices excluded), ascending.
  std::vector<int> neighbors(int i) const;

  struct Statistics
  {
    long long Rebuilds = 0;
    long long Repairs = 0;
    long long Flips = 0;
    long long Relocations = 0; ///< sites moved individually in repairs
  };
  const Statistics& statistics() const;

private:
  struct Impl;
  std::unique_ptr<Impl> Internals;
};

} // namespace cvt

#endif
