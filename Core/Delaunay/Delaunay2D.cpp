#include "Delaunay/Delaunay2D.h"

#include "Common/Errors.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace cvt
{

namespace
{
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<int, Kernel>;
using FaceBase = CGAL::Triangulation_face_base_with_info_2<int, Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
using Triangulation = CGAL::Delaunay_triangulation_2<Kernel, Tds>;
using Point = Kernel::Point_2;
using VertexHandle = Triangulation::Vertex_handle;
using FaceHandle = Triangulation::Face_handle;

constexpr int FrameVertex = -1;

Point point(const Eigen::VectorXd& sites, int i)
{
  return Point(sites[2 * i], sites[2 * i + 1]);
}

[[noreturn]] void throwDuplicate(const Eigen::VectorXd& sites)
{
  const int n = static_cast<int>(sites.size() / 2);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  auto key = [&](int i) { return std::make_pair(sites[2 * i], sites[2 * i + 1]); };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return key(a) < key(b); });
  for (int k = 1; k < n; ++k)
  {
    if (key(order[k - 1]) == key(order[k]))
    {
      const int a = std::min(order[k - 1], order[k]), b = std::max(order[k - 1], order[k]);
      std::ostringstream msg;
      msg << "sites " << a << " and " << b << " coincide at (" << sites[2 * a] << ", "
          << sites[2 * a + 1] << ")";
      throw InvalidSitesError(msg.str());
    }
  }
  throw InvalidSitesError("coincident sites");
}
} // namespace

struct Delaunay2D::Impl
{
  Triangulation Dt;
  std::vector<VertexHandle> SiteVertex;
  std::vector<int> SpatialOrder;
  std::vector<FaceHandle> Faces;          // finite faces; face->info() indexes this
  std::vector<Eigen::Vector2d> Circumcentres;
  Eigen::Vector2d ValidLower, ValidUpper; // sites must stay in here for the frame to hold
  Statistics Stats;
  // Reused storage of repair().
  std::vector<Point> OldPoints;
  std::vector<char> Restored;
  std::vector<std::pair<FaceHandle, int>> Stack;

  void rebuild(const Eigen::VectorXd& sites, const Eigen::Vector2d& lower,
    const Eigen::Vector2d& upper);
  bool repair(const Eigen::VectorXd& sites);
  void lawsonFlips();
  void indexFaces();
  void computeCircumcentres();
};

void Delaunay2D::Impl::rebuild(
  const Eigen::VectorXd& sites, const Eigen::Vector2d& lower, const Eigen::Vector2d& upper)
{
  const int n = static_cast<int>(sites.size() / 2);
  // Region R = bbox(domain ∪ sites), L its diagonal. Frame corners 4L beyond
  // R: a point of the domain is within 2L of every site in R grown by L/2,
  // but more than 4L from every frame vertex, so frame cells never reach it.
  Eigen::Vector2d lo = lower, hi = upper;
  for (int i = 0; i < n; ++i)
  {
    lo = lo.cwiseMin(Eigen::Vector2d(sites[2 * i], sites[2 * i + 1]));
    hi = hi.cwiseMax(Eigen::Vector2d(sites[2 * i], sites[2 * i + 1]));
  }
  const double diagonal = std::max((hi - lo).norm(), 1e-300);
  ValidLower = lo.array() - 0.5 * diagonal;
  ValidUpper = hi.array() + 0.5 * diagonal;
  const Eigen::Vector2d flo = lo.array() - 4.0 * diagonal;
  const Eigen::Vector2d fhi = hi.array() + 4.0 * diagonal;

  std::vector<std::pair<Point, int>> points;
  points.reserve(n + 4);
  for (int i = 0; i < n; ++i)
  {
    points.emplace_back(point(sites, i), i);
  }
  points.emplace_back(Point(flo.x(), flo.y()), FrameVertex);
  points.emplace_back(Point(fhi.x(), flo.y()), FrameVertex);
  points.emplace_back(Point(fhi.x(), fhi.y()), FrameVertex);
  points.emplace_back(Point(flo.x(), fhi.y()), FrameVertex);

  Dt.clear();
  Dt.insert(points.begin(), points.end());
  if (static_cast<int>(Dt.number_of_vertices()) != n + 4)
  {
    throwDuplicate(sites);
  }
  SiteVertex.assign(n, VertexHandle());
  SpatialOrder.clear();
  for (auto v = Dt.finite_vertices_begin(); v != Dt.finite_vertices_end(); ++v)
  {
    if (v->info() != FrameVertex)
    {
      SiteVertex[v->info()] = v;
      SpatialOrder.push_back(v->info());
    }
  }
  indexFaces();
  ++Stats.Rebuilds;
}

void Delaunay2D::Impl::indexFaces()
{
  Faces.clear();
  Faces.reserve(Dt.number_of_faces());
  for (auto f = Dt.all_faces_begin(); f != Dt.all_faces_end(); ++f)
  {
    f->info() = -1;
  }
  for (auto f = Dt.finite_faces_begin(); f != Dt.finite_faces_end(); ++f)
  {
    f->info() = static_cast<int>(Faces.size());
    Faces.push_back(f);
  }
}

bool Delaunay2D::Impl::repair(const Eigen::VectorXd& sites)
{
  const int n = static_cast<int>(SiteVertex.size());
  const auto orientation = Dt.geom_traits().orientation_2_object();
  auto inverted = [&](const FaceHandle& f) {
    return orientation(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point()) !=
      CGAL::LEFT_TURN;
  };

  OldPoints.resize(n);
  for (int i = 0; i < n; ++i)
  {
    OldPoints[i] = SiteVertex[i]->point();
    SiteVertex[i]->set_point(point(sites, i));
  }

  // Sites whose move inverts a triangle go back to their old position for
  // now; restoring one can invert a neighbouring triangle, so grow the set
  // until every triangle is positive (at worst all sites are restored: the
  // old, valid triangulation).
  Restored.assign(n, 0);
  std::vector<int> pending;
  auto restore = [&](const FaceHandle& f) {
    for (int k = 0; k < 3; ++k)
    {
      const int i = f->vertex(k)->info();
      if (i != FrameVertex && !Restored[i])
      {
        Restored[i] = 1;
        SiteVertex[i]->set_point(OldPoints[i]);
        pending.push_back(i);
      }
    }
  };
  for (const FaceHandle& f : Faces)
  {
    if (inverted(f))
    {
      restore(f);
    }
  }
  std::vector<int> moveLater;
  while (!pending.empty())
  {
    const int i = pending.back();
    pending.pop_back();
    moveLater.push_back(i);
    auto f = Dt.incident_faces(SiteVertex[i]);
    const auto done = f;
    do
    {
      if (!Dt.is_infinite(f) && inverted(f))
      {
        restore(f);
      }
    } while (++f != done);
  }
  if (8 * moveLater.size() > static_cast<std::size_t>(n))
  {
    return false; // too many conflicts: a rebuild is cheaper
  }

  lawsonFlips();

  // The restored sites move one by one; CGAL relocates a vertex whose star
  // would invert (remove + insert, same handle) and keeps the triangulation
  // Delaunay.
  std::sort(moveLater.begin(), moveLater.end());
  for (int i : moveLater)
  {
    if (Dt.move_if_no_collision(SiteVertex[i], point(sites, i)) != SiteVertex[i])
    {
      return false; // lands on another site: the rebuild reports the duplicate
    }
  }
  if (!moveLater.empty())
  {
    indexFaces(); // relocations replaced some faces
  }
  ++Stats.Repairs;
  Stats.Relocations += static_cast<long long>(moveLater.size());
  return true;
}

void Delaunay2D::Impl::lawsonFlips()
{
  // Every finite edge is tested once in memory order; a flip queues the
  // four edges around the new diagonal. Both faces of a flip are reused by
  // CGAL, so face indices stay valid. Infinite faces have index -1.
  const auto inCircle = Dt.geom_traits().side_of_oriented_circle_2_object();
  long long flips = 0;
  auto flipIfIllegal = [&](const FaceHandle& f, int k) {
    const FaceHandle g = f->neighbor(k);
    if (g->info() < 0)
    {
      return false;
    }
    const Point& opposite = g->vertex(g->index(f))->point();
    if (inCircle(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point(),
          opposite) != CGAL::ON_POSITIVE_SIDE)
    {
      return false;
    }
    Dt.flip(f, k);
    ++flips;
    for (int j = 0; j < 3; ++j)
    {
      Stack.emplace_back(f, j);
      Stack.emplace_back(g, j);
    }
    return true;
  };
  for (const FaceHandle& f : Faces)
  {
    for (int k = 0; k < 3; ++k)
    {
      if (f->info() < f->neighbor(k)->info() && flipIfIllegal(f, k))
      {
        while (!Stack.empty())
        {
          const auto [h, j] = Stack.back();
          Stack.pop_back();
          flipIfIllegal(h, j);
        }
      }
    }
  }
  Stats.Flips += flips;
}

void Delaunay2D::Impl::computeCircumcentres()
{
  Circumcentres.resize(Faces.size());
  const auto circumcentre = Dt.geom_traits().construct_circumcenter_2_object();
  for (std::size_t k = 0; k < Faces.size(); ++k)
  {
    const FaceHandle& f = Faces[k];
    const Point c =
      circumcentre(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
    Circumcentres[k] = Eigen::Vector2d(c.x(), c.y());
  }
}

Delaunay2D::Delaunay2D() : Internals(std::make_unique<Impl>()) {}
Delaunay2D::~Delaunay2D() = default;

void Delaunay2D::update(
  const Eigen::VectorXd& sites, const Eigen::Vector2d& lower, const Eigen::Vector2d& upper)
{
  if (sites.size() % 2 != 0)
  {
    throw InvalidSitesError("site coordinates must come in (x, y) pairs");
  }
  const int n = static_cast<int>(sites.size() / 2);
  bool inFrame = static_cast<int>(Internals->SiteVertex.size()) == n;
  for (int i = 0; i < n; ++i)
  {
    const double x = sites[2 * i], y = sites[2 * i + 1];
    if (!std::isfinite(x) || !std::isfinite(y))
    {
      std::ostringstream msg;
      msg << "site " << i << " has a non-finite coordinate (" << x << ", " << y << ")";
      throw InvalidSitesError(msg.str());
    }
    inFrame = inFrame && x > Internals->ValidLower.x() && x < Internals->ValidUpper.x() &&
      y > Internals->ValidLower.y() && y < Internals->ValidUpper.y();
  }
  if (!inFrame || !Internals->repair(sites))
  {
    Internals->rebuild(sites, lower, upper);
  }
  Internals->computeCircumcentres();
}

int Delaunay2D::numberOfSites() const
{
  return static_cast<int>(Internals->SiteVertex.size());
}

void Delaunay2D::voronoiCell(
  int i, std::vector<Eigen::Vector2d>& vertices, std::vector<int>& neighbors) const
{
  vertices.clear();
  neighbors.clear();
  const VertexHandle v = Internals->SiteVertex[i];
  auto face = Internals->Dt.incident_faces(v);
  const auto done = face;
  do
  {
    const int iv = face->index(v);
    vertices.push_back(Internals->Circumcentres[face->info()]);
    neighbors.push_back(face->vertex(Triangulation::cw(iv))->info());
  } while (++face != done);
}

const std::vector<int>& Delaunay2D::spatialOrder() const
{
  return Internals->SpatialOrder;
}

std::vector<int> Delaunay2D::neighbors(int i) const
{
  std::vector<int> result;
  auto w = Internals->Dt.incident_vertices(Internals->SiteVertex[i]);
  const auto done = w;
  do
  {
    if (!Internals->Dt.is_infinite(w) && w->info() != FrameVertex)
    {
      result.push_back(w->info());
    }
  } while (++w != done);
  std::sort(result.begin(), result.end());
  return result;
}

const Delaunay2D::Statistics& Delaunay2D::statistics() const
{
  return Internals->Stats;
}

} // namespace cvt
