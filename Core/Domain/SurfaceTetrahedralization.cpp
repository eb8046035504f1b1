#include "Domain/SurfaceTetrahedralization.h"

#ifdef CVT_HAVE_TETGEN
#define TETLIBRARY
#include <tetgen.h>
#endif

#include <algorithm>
#include <array>
#include <string>

namespace cvt
{
namespace detail
{

#ifdef CVT_HAVE_TETGEN

bool haveTetrahedralizer()
{
  return true;
}

namespace
{

// Keeps the regions of `tetrahedra` (separated by the surface triangles)
// that are in the solid; see the header.
void keepSolidRegions(const std::vector<Point3>& vertices, const std::vector<Triangle>& triangles,
  bool surfaceKept, std::vector<Tetrahedron>& tetrahedra,
  const std::function<bool(const Point3&)>& inSolid)
{
  auto centroid = [&](const Tetrahedron& t)
  {
    return Point3(
      (vertices[t[0]] + vertices[t[1]] + vertices[t[2]] + vertices[t[3]]) / 4.0);
  };
  std::vector<char> keep(tetrahedra.size(), 0);
  if (!surfaceKept)
  {
    for (std::size_t t = 0; t < tetrahedra.size(); ++t)
    {
      keep[t] = inSolid(centroid(tetrahedra[t])) ? 1 : 0;
    }
  }
  else
  {
    // Faces as sorted triples; a face shared by two tetrahedra joins them
    // unless it is a surface triangle.
    using Key = std::array<int, 3>;
    auto keyOf = [](int a, int b, int c)
    {
      Key k = { a, b, c };
      std::sort(k.begin(), k.end());
      return k;
    };
    std::vector<Key> surface;
    surface.reserve(triangles.size());
    for (const Triangle& t : triangles)
    {
      surface.push_back(keyOf(t[0], t[1], t[2]));
    }
    std::sort(surface.begin(), surface.end());
    std::vector<std::pair<Key, int>> faces;
    faces.reserve(4 * tetrahedra.size());
    for (std::size_t t = 0; t < tetrahedra.size(); ++t)
    {
      const Tetrahedron& v = tetrahedra[t];
      for (int f = 0; f < 4; ++f)
      {
        faces.emplace_back(
          keyOf(v[(f + 1) % 4], v[(f + 2) % 4], v[(f + 3) % 4]), static_cast<int>(t));
      }
    }
    std::sort(faces.begin(), faces.end());
    std::vector<std::vector<int>> neighbors(tetrahedra.size());
    for (std::size_t i = 0; i + 1 < faces.size(); ++i)
    {
      if (faces[i].first == faces[i + 1].first)
      {
        if (!std::binary_search(surface.begin(), surface.end(), faces[i].first))
        {
          neighbors[faces[i].second].push_back(faces[i + 1].second);
          neighbors[faces[i + 1].second].push_back(faces[i].second);
        }
        ++i;
      }
    }
    std::vector<char> seen(tetrahedra.size(), 0);
    std::vector<int> queue;
    for (std::size_t seed = 0; seed < tetrahedra.size(); ++seed)
    {
      if (seen[seed])
      {
        continue;
      }
      const char solid = inSolid(centroid(tetrahedra[seed])) ? 1 : 0;
      queue.assign(1, static_cast<int>(seed));
      seen[seed] = 1;
      for (std::size_t q = 0; q < queue.size(); ++q)
      {
        keep[queue[q]] = solid;
        for (int n : neighbors[queue[q]])
        {
          if (!seen[n])
          {
            seen[n] = 1;
            queue.push_back(n);
          }
        }
      }
    }
  }
  std::size_t kept = 0;
  for (std::size_t t = 0; t < tetrahedra.size(); ++t)
  {
    if (keep[t])
    {
      tetrahedra[kept++] = tetrahedra[t];
    }
  }
  tetrahedra.resize(kept);
}

} // namespace

bool tetrahedralizeSurface(const std::vector<Point3>& points,
  const std::vector<Triangle>& triangles, std::vector<Point3>& vertices,
  std::vector<Tetrahedron>& tetrahedra, std::string& error,
  const std::function<bool(const Point3&)>& inSolid)
{
  // Only the points the surface uses go to TetGen (an unused point would be
  // inserted as a vertex); `local` maps them back.
  std::vector<int> local(points.size(), -1), global;
  for (const Triangle& t : triangles)
  {
    for (int v : t)
    {
      if (local[v] < 0)
      {
        local[v] = static_cast<int>(global.size());
        global.push_back(v);
      }
    }
  }

  tetgenio in, out;
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(global.size());
  in.pointlist = new REAL[3 * global.size()];
  for (std::size_t i = 0; i < global.size(); ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      in.pointlist[3 * i + k] = points[global[i]][k];
    }
  }
  in.numberoffacets = static_cast<int>(triangles.size());
  in.facetlist = new tetgenio::facet[triangles.size()];
  for (std::size_t f = 0; f < triangles.size(); ++f)
  {
    tetgenio::facet& facet = in.facetlist[f];
    tetgenio::init(&facet);
    facet.numberofpolygons = 1;
    facet.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&facet.polygonlist[0]);
    facet.polygonlist[0].numberofvertices = 3;
    facet.polygonlist[0].vertexlist = new int[3];
    for (int k = 0; k < 3; ++k)
    {
      facet.polygonlist[0].vertexlist[k] = local[triangles[f][k]];
    }
  }

  // p: tetrahedralise the piecewise linear complex (boundary conforming);
  // Y: no Steiner points on the surface (TetGen's boundary Steiner points
  // are not exactly on it: the bunny lost 7e-8 of its volume), interior
  // ones only where needed; z: number from 0; Q: quiet. Without Y as a
  // fallback when the surface cannot be recovered as it is.
  bool done = false, surfaceKept = false;
  for (const char* attempt : { "pYzQ", "pzQ" })
  {
    std::string switches(attempt);
    try
    {
      tetgenio result;
      tetrahedralize(switches.data(), &in, &result);
      if (result.numberoftetrahedra > 0 && result.numberofcorners >= 4)
      {
        // tetgenio owns raw arrays: move them over by hand.
        std::swap(out.pointlist, result.pointlist);
        std::swap(out.numberofpoints, result.numberofpoints);
        std::swap(out.tetrahedronlist, result.tetrahedronlist);
        std::swap(out.numberoftetrahedra, result.numberoftetrahedra);
        std::swap(out.numberofcorners, result.numberofcorners);
        done = true;
        surfaceKept = switches.find('Y') != std::string::npos;
        break;
      }
    }
    catch (int code)
    {
      error = "TetGen failed to tetrahedralise the surface (error code " + std::to_string(code) + ")";
    }
  }
  if (!done)
  {
    if (error.empty())
    {
      error = "TetGen produced no tetrahedra for the surface";
    }
    return false;
  }
  // TetGen keeps the input points first, in order; Steiner points follow.
  vertices = points;
  std::vector<int> toGlobal(out.numberofpoints);
  for (int i = 0; i < out.numberofpoints; ++i)
  {
    if (i < static_cast<int>(global.size()))
    {
      toGlobal[i] = global[i];
    }
    else
    {
      toGlobal[i] = static_cast<int>(vertices.size());
      vertices.emplace_back(out.pointlist[3 * i], out.pointlist[3 * i + 1], out.pointlist[3 * i + 2]);
    }
  }
  tetrahedra.resize(out.numberoftetrahedra);
  for (int t = 0; t < out.numberoftetrahedra; ++t)
  {
    for (int k = 0; k < 4; ++k)
    {
      tetrahedra[t][k] = toGlobal[out.tetrahedronlist[t * out.numberofcorners + k]];
    }
  }
  if (inSolid)
  {
    keepSolidRegions(vertices, triangles, surfaceKept, tetrahedra, inSolid);
    if (tetrahedra.empty())
    {
      error = "no tetrahedron of TetGen's mesh is in the solid the surface's components bound";
      return false;
    }
  }
  return true;
}

#else

bool haveTetrahedralizer()
{
  return false;
}

bool tetrahedralizeSurface(const std::vector<Point3>&, const std::vector<Triangle>&,
  std::vector<Point3>&, std::vector<Tetrahedron>&, std::string& error,
  const std::function<bool(const Point3&)>&)
{
  error = "this build has no tetrahedraliser (TetGen not found): a non-convex surface "
          "domain needs one; pass a tetrahedral mesh instead";
  return false;
}

#endif

} // namespace detail
} // namespace cvt
