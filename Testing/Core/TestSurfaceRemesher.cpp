// Remeshing: the restricted Delaunay triangulation of known samplings, the
// quality of the bunny remesh at 5000 vertices (the targets), open
// surfaces keeping their boundary loops, sharp creases kept as edges (cube,
// tetrahedron, capped cylinder), determinism and bad parameters.
#include "Common/Errors.h"
#include "Domain/ConstraintCurves.h"
#include "Remesh/MeshQuality.h"
#include "Remesh/RestrictedDelaunaySurface.h"
#include "Remesh/SurfaceRemesher.h"
#include "Sampling/SurfaceSites.h"
#include "Voronoi/RestrictedVoronoiSurface.h"

#include "SurfaceTestShapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

using namespace cvt;
using namespace cvt::testing;

namespace
{
std::vector<Point3> pointsOf(const SurfaceSites& sites)
{
  std::vector<Point3> points(static_cast<std::size_t>(sites.size()));
  for (Eigen::Index i = 0; i < sites.size(); ++i)
  {
    points[i] = sites.Positions.segment<3>(3 * i);
  }
  return points;
}

// Every output triangle faces the way the input does where it lies.
void expectOrientedLike(const SurfaceDomain& input, const std::vector<Point3>& points,
  const std::vector<Triangle>& triangles)
{
  long long against = 0;
  for (const Triangle& t : triangles)
  {
    const Point3 centre = (points[t[0]] + points[t[1]] + points[t[2]]) / 3.0;
    const Eigen::Vector3d n = (points[t[1]] - points[t[0]]).cross(points[t[2]] - points[t[0]]);
    against += n.dot(input.normals()[input.closestPoint(centre).Face]) <= 0.0;
  }
  EXPECT_EQ(against, 0) << "triangles facing against the input";
}

// Every feature line of `curves` is a chain of remesh edges: its sites
// (and the fixed sites at its ends) in order along it, each consecutive
// pair an edge of the remesh.
void expectFeatureLinesKept(const ConstraintCurves& curves, const SurfaceRemeshResult& result)
{
  std::set<std::pair<int, int>> edges;
  for (const Triangle& t : result.Triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      edges.emplace(std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3]));
    }
  }
  const SurfaceDomain& domain = curves.domain();
  for (int c = curves.numberOfBoundaryLoops(); c < curves.size(); ++c)
  {
    std::vector<std::pair<double, int>> along;
    for (Eigen::Index i = 0; i < result.Sites.size(); ++i)
    {
      const Point3 p = result.Sites.Positions.segment<3>(3 * i);
      const int constraint = result.Sites.Constraints[i];
      if (constraint == c)
      {
        along.emplace_back(curves.closestPoint(p, c).ArcLength, static_cast<int>(i));
      }
      else if (constraint == FixedSite && !curves.isClosed(c))
      {
        if (p == domain.vertices()[curves.vertices(c).front()])
        {
          along.emplace_back(0.0, static_cast<int>(i));
        }
        if (p == domain.vertices()[curves.vertices(c).back()])
        {
          along.emplace_back(curves.length(c), static_cast<int>(i));
        }
      }
    }
    std::sort(along.begin(), along.end());
    ASSERT_GE(along.size(), 2u) << "line " << c;
    const std::size_t pairs = curves.isClosed(c) ? along.size() : along.size() - 1;
    for (std::size_t k = 0; k < pairs; ++k)
    {
      const int a = along[k].second, b = along[(k + 1) % along.size()].second;
      EXPECT_TRUE(edges.count({ std::min(a, b), std::max(a, b) }))
        << "line " << c << ": sites " << a << " and " << b << " are not connected";
    }
  }
}

double relativeHausdorff(const SurfaceDomain& input, const SurfaceRemeshResult& result)
{
  const SurfaceDomain remesh = SurfaceDomain::fromTriangles(pointsOf(result.Sites), result.Triangles);
  return hausdorffDistance(input, remesh, 8) / input.diagonal();
}
} // namespace

TEST(RestrictedDelaunaySurface, SitesAtIcosphereVerticesGiveTheIcosphere)
{
  // The coarse icosphere's vertices are vertices of the fine one; on the
  // fine sphere their restricted Delaunay triangulation is the coarse mesh.
  const TriangleSurface coarse = icosphere(2);
  const SurfaceDomain fine = domainOf(icosphere(5));
  Eigen::VectorXd x(3 * coarse.Points.size());
  for (std::size_t i = 0; i < coarse.Points.size(); ++i)
  {
    x.segment<3>(3 * static_cast<Eigen::Index>(i)) = coarse.Points[i];
  }
  RestrictedVoronoiSurface rvd(fine, Density());
  RestrictedVoronoiSurface::Request request;
  request.DualTriangles = true;
  rvd.compute(x, request);
  const RestrictedDelaunaySurface mesh(rvd.numberOfSites(), rvd.dualTriangles());
  EXPECT_TRUE(mesh.report().isClosedManifold()) << mesh.report().describe();
  std::set<Triangle> expected, got;
  for (Triangle t : coarse.Triangles)
  {
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    expected.insert(t);
  }
  for (Triangle t : mesh.triangles())
  {
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    got.insert(t);
  }
  EXPECT_EQ(got, expected);
}

TEST(RestrictedDelaunaySurface, ReportsDefects)
{
  // Two triangles sharing an edge the same way, a dangling one and a triple
  // present in both orientations.
  const RestrictedDelaunaySurface mesh(6, { { 0, 1, 2 }, { 0, 1, 3 }, { 3, 4, 5 }, { 3, 5, 4 } });
  const RestrictedDelaunaySurface::Report& r = mesh.report();
  EXPECT_EQ(r.Triangles, 2);
  EXPECT_EQ(r.DroppedBothOrientations, 2);
  EXPECT_EQ(r.InconsistentEdges, 1);
  EXPECT_EQ(r.BoundaryEdges, 4);
  EXPECT_EQ(r.IsolatedSites, 2);
  EXPECT_FALSE(r.isManifold());
}

TEST(SurfaceRemesher, BunnyAt5000VerticesMeetsTheQualityTargets)
{
  const SurfaceDomain bunnySurface = domainOf(bunny());
  SurfaceRemeshParameters parameters;
  parameters.NumberOfSites = 5000;
  parameters.MaximumIterations = 100;
  parameters.CornerDefect = M_PI / 4;
  const SurfaceRemeshResult result = remeshSurface(bunnySurface, Density(), parameters);
  const std::vector<Point3> points = pointsOf(result.Sites);

  EXPECT_TRUE(result.Mesh.isClosedManifold()) << result.Mesh.describe();
  EXPECT_EQ(result.Mesh.IsolatedSites, 0);
  // Closed genus 0: V - E + F = 2 with E = 3F/2.
  EXPECT_EQ(5000 - static_cast<long long>(result.Triangles.size()) / 2, 2);
  expectOrientedLike(bunnySurface, points, result.Triangles);

  const MeshQuality q = measureMeshQuality(points, result.Triangles);
  const SurfaceDomain remesh = SurfaceDomain::fromTriangles(points, result.Triangles);
  const double hausdorff = hausdorffDistance(bunnySurface, remesh, 8) / bunnySurface.diagonal();
  RecordProperty("valence6", std::to_string(q.InteriorValence6));
  RecordProperty("minimum_angle", std::to_string(q.MinimumAngle));
  RecordProperty("below30", std::to_string(q.FractionBelow30));
  RecordProperty("hausdorff", std::to_string(hausdorff));
  EXPECT_GE(q.InteriorValence6, 0.75);
  EXPECT_GE(q.MinimumAngle, 25.0);
  EXPECT_LT(q.FractionBelow30, 0.0005);
  EXPECT_LT(hausdorff, 0.005);
  EXPECT_EQ(remesh.report().describe(), "");
  EXPECT_TRUE(remesh.isClosed());
}

TEST(SurfaceRemesher, OpenSurfacesKeepTheirBoundaryLoops)
{
  const SurfaceDomain sphereWithHoles =
    domainOf(withHoles(icosphere(4), { { 1, 0, 0 }, { -1, 0.3, 0 }, { 0, 0, 1 } }, 0.45));
  const SurfaceDomain plateWithHoles = domainOf(plate(10, { 22, 23, 32, 33, 66, 67, 76, 77 }));
  const SurfaceDomain cylinder = domainOf(openCylinder(48, 24));
  for (const SurfaceDomain* input : { &sphereWithHoles, &plateWithHoles, &cylinder })
  {
    SurfaceRemeshParameters parameters;
    parameters.NumberOfSites = 1500;
    parameters.MaximumIterations = 60;
    parameters.CornerDefect = M_PI / 4;
    const SurfaceRemeshResult result = remeshSurface(*input, Density(), parameters);
    EXPECT_TRUE(result.Mesh.isManifold()) << result.Mesh.describe();
    EXPECT_EQ(result.Mesh.BoundaryLoops, static_cast<long long>(input->boundaryLoops().size()))
      << result.Mesh.describe();
    EXPECT_EQ(result.Mesh.IsolatedSites, 0);
    const std::vector<Point3> points = pointsOf(result.Sites);
    expectOrientedLike(*input, points, result.Triangles);
    // The remesh's boundary runs through the boundary sites.
    const SurfaceDomain remesh = SurfaceDomain::fromTriangles(points, result.Triangles);
    for (const std::vector<int>& loop : remesh.boundaryLoops())
    {
      for (int v : loop)
      {
        EXPECT_NE(result.Sites.Constraints[v], FreeSite) << "a free site on the remesh boundary";
      }
    }
    EXPECT_LT(hausdorffDistance(*input, remesh, 4), 0.02 * input->diagonal());
  }
}

// Two square holes touching at one corner: the pinch point is split in the
// domain (one copy per fan), and its two copies, both boundary corners,
// get one fixed site, not two that coincide.
TEST(SurfaceRemesher, PinchedBoundaryCornerGetsOneSite)
{
  const SurfaceDomain pinched = domainOf(plate(10, { 44, 55 }));
  ASSERT_EQ(pinched.report().SplitVertices, 1);
  ASSERT_EQ(pinched.numberOfVertices(), 122);
  SurfaceRemeshParameters parameters;
  parameters.NumberOfSites = 600;
  parameters.MaximumIterations = 30;
  parameters.CornerDefect = M_PI / 4;
  const SurfaceRemeshResult random = remeshSurface(pinched, Density(), parameters);
  // 4 outer corners, 4 + 4 hole corners, one of them shared.
  EXPECT_EQ(random.FixedSites, 11);
  EXPECT_EQ(random.Sites.size(), 600);

  parameters.Initial = SurfaceRemeshParameters::InitialSites::MeshVertices;
  const SurfaceRemeshResult vertices = remeshSurface(pinched, Density(), parameters);
  EXPECT_EQ(vertices.Sites.size(), 121); // one site per distinct vertex position
  EXPECT_EQ(vertices.FixedSites, 11);
}

// Specks: tiny isolated triangles just above a plate, as marching-cubes
// output of a CT scan has by the hundred. Their boundary loops, far shorter
// than a spacing, get no sites: 3 sites on each were pushed by the plate's
// cells onto one corner, and every optimizer step then failed on
// coincident sites (the remesh stalled).
TEST(SurfaceRemesher, SpecksShorterThanASpacingGetNoSites)
{
  TriangleSurface specks = plate(20);
  for (int k = 0; k < 6; ++k)
  {
    const int first = static_cast<int>(specks.Points.size());
    const Point3 corner(0.13 + 0.15 * k, 0.2 + 0.1 * k, 0.002);
    specks.Points.push_back(corner);
    specks.Points.push_back(corner + Point3(0.004, 0.0, 0.0));
    specks.Points.push_back(corner + Point3(0.0, 0.004, 0.0));
    specks.Triangles.push_back({ first, first + 1, first + 2 });
  }
  const SurfaceDomain domain = domainOf(specks);
  ASSERT_EQ(domain.boundaryLoops().size(), 7u);
  SurfaceRemeshParameters parameters;
  parameters.NumberOfSites = 400;
  parameters.MaximumIterations = 100;
  const SurfaceRemeshResult result = remeshSurface(domain, Density(), parameters);
  const ConstraintCurves curves(domain);
  for (Eigen::Index i = 0; i < result.Sites.size(); ++i)
  {
    const int c = result.Sites.Constraints[i];
    EXPECT_TRUE(c < 0 || curves.length(c) > 1.0) << "site " << i << " on speck " << c;
  }
  // The optimization progresses (stalled: 15x in 130 iterations; without
  // the specks 1000x in 80), at about one evaluation per iteration (each
  // failed trial is one more: 1430 in 130 iterations).
  EXPECT_GT(result.Optimization.History.front().GradientNorm / result.Optimization.final().GradientNorm, 100.0);
  EXPECT_LT(result.Optimization.final().Evaluations, 2 * result.Optimization.final().Iteration + 10);
  EXPECT_EQ(result.Mesh.IsolatedSites, 0) << result.Mesh.describe();
}

// A voxel staircase (a tilted plane sampled as marching cubes would see
// it: heights rounded to voxels twice the grid step, risers of 63 degrees):
// its step edges are sharper than the default feature angle, but no crease
// at 400 sites. Corners and lines that would fix more than a tenth of the
// sites are left out as noise; on request they are kept.
TEST(SurfaceRemesher, StaircaseEdgesAreNoiseNotCreases)
{
  TriangleSurface stairs = plate(40);
  for (Point3& p : stairs.Points)
  {
    const double voxel = 0.05;
    p.z() = voxel * std::floor(0.8 * (p.x() + 0.37 * p.y()) / voxel);
  }
  const SurfaceDomain domain = domainOf(stairs);
  SurfaceRemeshParameters parameters;
  parameters.NumberOfSites = 400;
  parameters.MaximumIterations = 40;
  parameters.CornerDefect = M_PI / 4;
  const SurfaceRemeshResult noisy = remeshSurface(domain, Density(), parameters);
  EXPECT_GT(noisy.NoisyFixedSites, 40); // > 10% of 400
  EXPECT_GT(noisy.NoisyFeatureLines, 20);
  EXPECT_EQ(noisy.FeatureLines, 0);
  EXPECT_EQ(noisy.FeatureEdges, 0);
  EXPECT_EQ(noisy.FixedSites, 0);
  for (int c : noisy.Sites.Constraints)
  {
    EXPECT_NE(c, FixedSite);
    EXPECT_LT(c, 1); // free, or on the one boundary loop
  }
  EXPECT_GT(noisy.Optimization.History.front().GradientNorm / noisy.Optimization.final().GradientNorm, 10.0);
  // Kept, the steps' corners and ends would take more than all the sites.
  parameters.MaximumFixedSiteFraction = 1.0;
  EXPECT_THROW(remeshSurface(domain, Density(), parameters), InvalidSitesError);
  // Without the corners and with more sites they fit, and are kept.
  parameters.CornerDefect = 0.0;
  parameters.NumberOfSites = 2000;
  const SurfaceRemeshResult kept = remeshSurface(domain, Density(), parameters);
  EXPECT_EQ(kept.NoisyFixedSites, 0);
  EXPECT_GT(kept.FeatureLines, 20);
  EXPECT_GT(kept.FixedSites, 40);
  parameters.MaximumFixedSiteFraction = -1.0;
  EXPECT_THROW(remeshSurface(domain, Density(), parameters), InvalidArgumentError);
}

TEST(SurfaceRemesher, CubeKeepsItsTwelveEdgesAndEightCorners)
{
  const SurfaceDomain box = domainOf(cube(4));
  SurfaceRemeshParameters parameters;
  parameters.NumberOfSites = 800;
  parameters.MaximumIterations = 60;
  parameters.CornerDefect = M_PI / 4;
  const SurfaceRemeshResult result = remeshSurface(box, Density(), parameters);
  EXPECT_EQ(result.FeatureLines, 12);
  EXPECT_EQ(result.FixedSites, 8);
  EXPECT_TRUE(result.Mesh.isClosedManifold()) << result.Mesh.describe();
  EXPECT_EQ(result.Mesh.IsolatedSites, 0);
  const std::vector<Point3> points = pointsOf(result.Sites);
  expectOrientedLike(box, points, result.Triangles);
  // Every vertex on the cube, every corner a vertex, and every triangle
  // in one face's plane: no triangle cuts an edge.
  int corners = 0;
  for (const Point3& p : points)
  {
    EXPECT_NEAR(p.cwiseAbs().maxCoeff(), 1.0, 1e-14);
    corners += p.cwiseAbs() == Point3(1, 1, 1);
  }
  EXPECT_EQ(corners, 8);
  for (const Triangle& t : result.Triangles)
  {
    bool inAFace = false;
    for (int axis = 0; axis < 3; ++axis)
    {
      for (double side : { -1.0, 1.0 })
      {
        inAFace = inAFace ||
          (std::abs(points[t[0]][axis] - side) < 1e-14 && std::abs(points[t[1]][axis] - side) < 1e-14 &&
            std::abs(points[t[2]][axis] - side) < 1e-14);
      }
    }
    EXPECT_TRUE(inAFace) << "triangle (" << t[0] << ", " << t[1] << ", " << t[2] << ") cuts an edge";
  }
  expectFeatureLinesKept(ConstraintCurves(box, parameters.FeatureAngle, surfaceCorners(box, M_PI / 4)), result);
  const double kept = relativeHausdorff(box, result);
  RecordProperty("hausdorff", std::to_string(kept));
  EXPECT_LT(kept, 1e-9);

  // Without feature lines the edges are cut.
  parameters.FeatureAngle = 0.0;
  const SurfaceRemeshResult cut = remeshSurface(box, Density(), parameters);
  EXPECT_EQ(cut.FeatureLines, 0);
  EXPECT_GT(relativeHausdorff(box, cut), 1e-3);
}

TEST(SurfaceRemesher, TetrahedronTipsAreInTheRemesh)
{
  // libcgal-demo's tetrahedron.off, with the settings of `cvt surface -n
  // 1000 -i 30`: with its corners fixed but its edges free, a tip's cell
  // could be ringed by a neighbour's and its site left out of the remesh.
  TriangleSurface tetrahedron;
  tetrahedron.Points = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
  tetrahedron.Triangles = { { 0, 1, 2 }, { 0, 3, 1 }, { 0, 2, 3 }, { 1, 3, 2 } };
  const SurfaceDomain domain = domainOf(tetrahedron);
  SurfaceRemeshParameters parameters;
  parameters.NumberOfSites = 1000;
  parameters.MaximumIterations = 30;
  parameters.CornerDefect = M_PI / 4;
  const SurfaceRemeshResult result = remeshSurface(domain, Density(), parameters);
  EXPECT_EQ(result.FeatureLines, 6);
  EXPECT_EQ(result.FixedSites, 4);
  EXPECT_TRUE(result.Mesh.isClosedManifold()) << result.Mesh.describe();
  EXPECT_EQ(result.Mesh.IsolatedSites, 0);
  EXPECT_EQ(1000 - static_cast<long long>(result.Triangles.size()) / 2, 2);
  expectFeatureLinesKept(ConstraintCurves(domain, parameters.FeatureAngle, surfaceCorners(domain, M_PI / 4)), result);
  const double hausdorff = relativeHausdorff(domain, result);
  RecordProperty("hausdorff", std::to_string(hausdorff));
  EXPECT_LT(hausdorff, 1e-9);
}

TEST(SurfaceRemesher, CappedCylinderKeepsItsRims)
{
  // Closed creases without a junction on a surface that is curved elsewhere.
  const SurfaceDomain can = domainOf(cappedCylinder(64, 16));
  SurfaceRemeshParameters parameters;
  parameters.NumberOfSites = 1200;
  parameters.MaximumIterations = 60;
  parameters.CornerDefect = M_PI / 4;
  const SurfaceRemeshResult result = remeshSurface(can, Density(), parameters);
  EXPECT_EQ(result.FeatureLines, 2);
  EXPECT_TRUE(result.Mesh.isClosedManifold()) << result.Mesh.describe();
  EXPECT_EQ(result.Mesh.IsolatedSites, 0);
  expectFeatureLinesKept(ConstraintCurves(can, parameters.FeatureAngle, surfaceCorners(can, M_PI / 4)), result);
  const double kept = relativeHausdorff(can, result);
  parameters.FeatureAngle = 0.0;
  const double cut = relativeHausdorff(can, remeshSurface(can, Density(), parameters));
  RecordProperty("hausdorff", std::to_string(kept));
  RecordProperty("hausdorff_without_features", std::to_string(cut));
  EXPECT_LT(kept, 0.5 * cut);
}

TEST(SurfaceRemesher, LloydAlsoWorksAndResultsAreDeterministic)
{
  const SurfaceDomain sphere = domainOf(icosphere(4));
  SurfaceRemeshParameters parameters;
  parameters.NumberOfSites = 800;
  parameters.TheMethod = Method::Lloyd;
  parameters.MaximumIterations = 80;
  parameters.RandomSeed = 9;
  const SurfaceRemeshResult a = remeshSurface(sphere, Density(), parameters);
  const SurfaceRemeshResult b = remeshSurface(sphere, Density(), parameters);
  EXPECT_TRUE(a.Mesh.isClosedManifold()) << a.Mesh.describe();
  EXPECT_EQ(a.OptimizerName, "Lloyd");
  EXPECT_TRUE((a.Sites.Positions.array() == b.Sites.Positions.array()).all());
  EXPECT_EQ(a.Triangles, b.Triangles);
  EXPECT_EQ(a.Energy, b.Energy);
  EXPECT_NEAR(a.Masses.sum(), sphere.area(), 1e-12 * sphere.area());
}

TEST(SurfaceRemesher, BadParameters)
{
  const SurfaceDomain sphere = domainOf(icosphere(2));
  SurfaceRemeshParameters parameters;
  parameters.NumberOfSites = 0;
  EXPECT_THROW(remeshSurface(sphere, Density(), parameters), InvalidSitesError);
  parameters.NumberOfSites = MaximumNumberOfSurfaceSites + 1;
  EXPECT_THROW(remeshSurface(sphere, Density(), parameters), InvalidSitesError);
  parameters.NumberOfSites = 100;
  parameters.TheMethod = Method::Newton;
  EXPECT_THROW(remeshSurface(sphere, Density(), parameters), InvalidArgumentError);
  parameters.TheMethod = Method::LBFGS;
  parameters.LBFGSMemory = 0;
  EXPECT_THROW(remeshSurface(sphere, Density(), parameters), InvalidArgumentError);
  // Too few sites for the boundary loops of an open surface.
  const SurfaceDomain holes = domainOf(plate(8, { 9, 14, 49, 54 }));
  SurfaceRemeshParameters few;
  few.NumberOfSites = 10;
  EXPECT_THROW(remeshSurface(holes, Density(), few), InvalidSitesError);
  // Given sites that coincide once projected.
  SurfaceRemeshParameters given;
  given.Initial = SurfaceRemeshParameters::InitialSites::Given;
  given.GivenSites = Eigen::VectorXd(6);
  given.GivenSites << 0, 0, 2, 0, 0, 3;
  EXPECT_THROW(remeshSurface(sphere, Density(), given), InvalidSitesError);
  // Feature angles outside [0, 180] degrees.
  SurfaceRemeshParameters sharp;
  for (double angle : { -0.1, M_PI + 0.1, std::nan("") })
  {
    sharp.FeatureAngle = angle;
    EXPECT_THROW(remeshSurface(sphere, Density(), sharp), InvalidArgumentError);
  }
  // No site left for the interior after the fixed ones (the cube's 8
  // corners) and those on the feature lines.
  SurfaceRemeshParameters crowded;
  crowded.NumberOfSites = 8;
  crowded.CornerDefect = M_PI / 4;
  EXPECT_THROW(remeshSurface(domainOf(cube(4)), Density(), crowded), InvalidSitesError);
  // The message says what to change: more sites, and with feature lines
  // also the feature angle.
  const auto messageOf = [](const SurfaceDomain& domain, const SurfaceRemeshParameters& p) {
    try
    {
      remeshSurface(domain, Density(), p);
    }
    catch (const InvalidSitesError& e)
    {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string crowdedMessage = messageOf(domainOf(cube(4)), crowded);
  EXPECT_NE(crowdedMessage.find("too few sites"), std::string::npos) << crowdedMessage;
  EXPECT_NE(crowdedMessage.find("use more sites, or fewer feature lines (a larger feature angle"),
    std::string::npos) << crowdedMessage;
  const std::string fewMessage = messageOf(holes, few);
  EXPECT_NE(fewMessage.find(": use more sites"), std::string::npos) << fewMessage;
  EXPECT_EQ(fewMessage.find("feature angle"), std::string::npos) << fewMessage;
  // A density with the wrong number of vertex values.
  EXPECT_THROW(remeshSurface(sphere, Density::piecewiseLinear({ 1.0, 2.0 }), SurfaceRemeshParameters()),
    InvalidDensityError);
}
