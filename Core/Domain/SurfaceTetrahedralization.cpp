#include "Domain/SurfaceTetrahedralization.h"

#ifdef CVT_HAVE_TETGEN
#define TETLIBRARY
#include <tetgen.h>
#endif

#include <algorithm>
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

bool tetrahedralizeSurface(const std::vector<Point3>& points,
  const std::vector<Triangle>& triangles, std::vector<Point3>& vertices,
  std::vector<Tetrahedron>& tetrahedra, std::string& error)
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
  bool done = false;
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
  return true;
}

#else

bool haveTetrahedralizer()
{
  return false;
}

bool tetrahedralizeSurface(const std::vector<Point3>&, const std::vector<Triangle>&,
  std::vector<Point3>&, std::vector<Tetrahedron>&, std::string& error)
{
  error = "this build has no tetrahedraliser (TetGen not found): a non-convex surface "
          "domain needs one; pass a tetrahedral mesh instead";
  return false;
}

#endif

} // namespace detail
} // namespace cvt
