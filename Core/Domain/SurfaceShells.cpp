#include "Domain/SurfaceShells.h"

#include "Common/Errors.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <Eigen/Geometry>

#include <sstream>

namespace cvt
{
namespace detail
{

namespace
{
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
using SideOf = CGAL::Side_of_triangle_mesh<Mesh, Kernel>;
} // namespace

struct SurfaceShells::Impl
{
  const std::vector<Point3>* Points = nullptr;
  const std::vector<Triangle>* Triangles = nullptr;
  std::vector<int> ShellOf;
  std::vector<std::vector<int>> TrianglesOf;
  std::vector<Eigen::AlignedBox3d> Boxes;
  // Built on first use: a mesh per shell and its point-location tree
  // (the tree refers to the mesh, so both live here).
  mutable std::vector<std::unique_ptr<Mesh>> Meshes;
  mutable std::vector<std::unique_ptr<SideOf>> Sides;

  const SideOf& side(int k) const
  {
    if (!Sides[k])
    {
      auto mesh = std::make_unique<Mesh>();
      std::vector<Mesh::Vertex_index> local(Points->size());
      std::vector<char> added(Points->size(), 0);
      for (int t : TrianglesOf[k])
      {
        Mesh::Vertex_index v[3];
        for (int c = 0; c < 3; ++c)
        {
          const int i = (*Triangles)[t][c];
          if (!added[i])
          {
            const Point3& p = (*Points)[i];
            local[i] = mesh->add_vertex(Kernel::Point_3(p.x(), p.y(), p.z()));
            added[i] = 1;
          }
          v[c] = local[i];
        }
        // Triangles of a closed, manifold, consistently oriented shell:
        // add_face cannot fail (orientation does not matter to the ray
        // parity, but Surface_mesh wants it consistent, which it is).
        if (mesh->add_face(v[0], v[1], v[2]) == Mesh::null_face())
        {
          std::ostringstream msg;
          msg << "connected component " << k << " of the surface is not a closed manifold shell "
              << "(triangle " << t << ")";
          throw InvalidDomainError(msg.str());
        }
      }
      Sides[k] = std::make_unique<SideOf>(*mesh);
      Meshes[k] = std::move(mesh);
    }
    return *Sides[k];
  }
};

SurfaceShells::SurfaceShells(const std::vector<Point3>& points,
  const std::vector<Triangle>& triangles, std::vector<int> shellOf, int count)
  : Internals(std::make_unique<Impl>())
{
  Impl& d = *Internals;
  d.Points = &points;
  d.Triangles = &triangles;
  d.ShellOf = std::move(shellOf);
  d.TrianglesOf.resize(count);
  d.Boxes.resize(count);
  d.Meshes.resize(count);
  d.Sides.resize(count);
  for (std::size_t t = 0; t < triangles.size(); ++t)
  {
    const int k = d.ShellOf[t];
    d.TrianglesOf[k].push_back(static_cast<int>(t));
    for (int v : triangles[t])
    {
      d.Boxes[k].extend(points[v]);
    }
  }
}

SurfaceShells::~SurfaceShells() = default;

int SurfaceShells::count() const
{
  return static_cast<int>(Internals->TrianglesOf.size());
}

int SurfaceShells::shellOf(int triangle) const
{
  return Internals->ShellOf[triangle];
}

int SurfaceShells::numberOfTriangles(int shell) const
{
  return static_cast<int>(Internals->TrianglesOf[shell].size());
}

double SurfaceShells::diameter(int shell) const
{
  return Internals->Boxes[shell].diagonal().norm();
}

double SurfaceShells::signedVolume(int shell) const
{
  const Impl& d = *Internals;
  const Point3 origin = d.Boxes[shell].center();
  double volume = 0.0;
  for (int t : d.TrianglesOf[shell])
  {
    const Triangle& v = (*d.Triangles)[t];
    volume += ((*d.Points)[v[0]] - origin)
                .dot(((*d.Points)[v[1]] - origin).cross((*d.Points)[v[2]] - origin));
  }
  return volume / 6.0;
}

bool SurfaceShells::strictlyInside(int shell, const Point3& p) const
{
  const Impl& d = *Internals;
  if (!d.Boxes[shell].contains(p))
  {
    return false;
  }
  const CGAL::Bounded_side side = d.side(shell)(Kernel::Point_3(p.x(), p.y(), p.z()));
  if (side == CGAL::ON_BOUNDARY)
  {
    std::ostringstream msg;
    msg << "connected components of the surface touch: point (" << p.x() << ", " << p.y()
        << ", " << p.z() << ") is on component " << shell
        << "; the parts and cavities of a domain must be disjoint";
    throw InvalidDomainError(msg.str());
  }
  return side == CGAL::ON_BOUNDED_SIDE;
}

int SurfaceShells::depth(int shell) const
{
  const Impl& d = *Internals;
  const Point3& p = (*d.Points)[(*d.Triangles)[d.TrianglesOf[shell].front()][0]];
  int depth = 0;
  for (int k = 0; k < count(); ++k)
  {
    if (k != shell && strictlyInside(k, p))
    {
      ++depth;
    }
  }
  return depth;
}

bool SurfaceShells::inSolid(const Point3& p) const
{
  int inside = 0;
  for (int k = 0; k < count(); ++k)
  {
    inside += strictlyInside(k, p) ? 1 : 0;
  }
  return inside % 2 == 1;
}

} // namespace detail
} // namespace cvt
