// CircumsphereFilter (the floating-point filter of Delaunay3D's check):
// wherever it answers, its answer is CGAL's exact orientation and
// side_of_oriented_sphere; it must defer (answer 0) on exactly co-spherical
// and coplanar points, and it must answer for points clearly off the sphere
// (else the filter would be useless and the test vacuous).
#include "Common/Random.h"
#include "Delaunay/CircumsphereFilter.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <array>
#include <cmath>

namespace
{

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CPoint = Kernel::Point_3;
using cvt::CircumsphereFilter;
using Vector = Eigen::Vector3d;

CPoint cgal(const Vector& p)
{
  return CPoint(p.x(), p.y(), p.z());
}

int exactSide(const std::array<Vector, 4>& t, const Vector& o)
{
  const CGAL::Oriented_side s =
    CGAL::side_of_oriented_sphere(cgal(t[0]), cgal(t[1]), cgal(t[2]), cgal(t[3]), cgal(o));
  return s == CGAL::ON_POSITIVE_SIDE ? 1 : s == CGAL::ON_NEGATIVE_SIDE ? -1 : 0;
}

int exactOrientation(const std::array<Vector, 4>& t)
{
  const CGAL::Orientation o = CGAL::orientation(cgal(t[0]), cgal(t[1]), cgal(t[2]), cgal(t[3]));
  return o == CGAL::POSITIVE ? 1 : o == CGAL::NEGATIVE ? -1 : 0;
}

CircumsphereFilter filterOf(const std::array<Vector, 4>& t)
{
  CircumsphereFilter f;
  f.set(t[0].data(), t[1].data(), t[2].data(), t[3].data());
  return f;
}

// The circumcentre of a tetrahedron (in floating point; only to place
// points near its sphere).
Vector circumcentre(const std::array<Vector, 4>& t)
{
  Eigen::Matrix3d a;
  Vector b;
  for (int i = 0; i < 3; ++i)
  {
    a.row(i) = (t[i + 1] - t[0]).transpose();
    b[i] = 0.5 * (t[i + 1] - t[0]).squaredNorm();
  }
  return t[0] + a.fullPivLu().solve(b);
}

Vector randomUnit(cvt::RandomGenerator& random)
{
  for (;;)
  {
    const Vector u(2 * random.uniform() - 1, 2 * random.uniform() - 1, 2 * random.uniform() - 1);
    if (u.squaredNorm() > 1e-4 && u.squaredNorm() <= 1.0)
    {
      return u.normalized();
    }
  }
}

} // namespace

// Random positively oriented tetrahedra at several scales and offsets from
// the origin (cancellation in the differences), and points within relative
// 0 to 1e-3 of their circumspheres, inside and out.
TEST(CircumsphereFilter, AgreesWithExactPredicateNearTheSphere)
{
  cvt::RandomGenerator random(11);
  const double offsets[] = { 0.0, 1e-17, 1e-16, 3e-16, 1e-15, 3e-15, 1e-14, 1e-13, 1e-12, 1e-9,
    1e-6, 1e-3 };
  const double scales[] = { 1e-6, 1e-2, 1.0, 1e4 };
  const double shifts[] = { 0.0, 1.0, 1e3 };
  int answered = 0, deferred = 0, disagreements = 0, orientationsAnswered = 0;
  for (double scale : scales)
  {
    for (double shift : shifts)
    {
      for (int trial = 0; trial < 60; ++trial)
      {
        std::array<Vector, 4> t;
        for (Vector& p : t)
        {
          p = Vector::Constant(shift * scale) +
            scale * Vector(random.uniform(), random.uniform(), random.uniform());
        }
        if (exactOrientation(t) < 0)
        {
          std::swap(t[2], t[3]);
        }
        const CircumsphereFilter f = filterOf(t);
        const int o = f.orientation();
        if (o != 0)
        {
          ++orientationsAnswered;
          EXPECT_EQ(o, exactOrientation(t));
        }
        if (exactOrientation(t) <= 0)
        {
          continue;
        }
        const Vector centre = circumcentre(t);
        const double radius = (t[0] - centre).norm();
        for (int sample = 0; sample < 20; ++sample)
        {
          const Vector u = randomUnit(random);
          for (double offset : offsets)
          {
            for (double sign : { -1.0, 1.0 })
            {
              const Vector p = centre + (radius * (1.0 + sign * offset)) * u;
              const int certain = f.sideOfSphere(p.data());
              if (certain == 0)
              {
                ++deferred;
                continue;
              }
              ++answered;
              if (certain != exactSide(t, p))
              {
                ++disagreements;
              }
            }
          }
        }
      }
    }
  }
  EXPECT_EQ(disagreements, 0);
  EXPECT_GT(answered, 50000);     // far from the sphere it decides
  EXPECT_GT(deferred, 5000);      // within rounding it defers
  EXPECT_GT(orientationsAnswered, 700);
}

// Exactly co-spherical and coplanar configurations (the corners of a cube,
// the normal case of a converged grid) must be left to the exact test, at
// any scale; a point just off a face must get the exact orientation.
TEST(CircumsphereFilter, DefersOnExactlyCosphericalAndCoplanarPoints)
{
  for (double scale : { 1e-8, 0.125, 1.0, 3.0, 1e6 })
  {
    for (double shift : { 0.0, 0.5, 1e3 })
    {
      const auto corner = [&](int k)
      { return Vector(shift + scale * (k & 1), shift + scale * ((k >> 1) & 1), shift + scale * ((k >> 2) & 1)); };
      // Every positively oriented tetrahedron of cube corners, against the
      // other corners (all on its sphere, exactly: they are co-spherical in
      // the rounded coordinates too when the exact predicate says 0).
      for (int a = 0; a < 8; ++a)
        for (int b = 0; b < 8; ++b)
          for (int c = 0; c < 8; ++c)
            for (int d = 0; d < 8; ++d)
            {
              if (a == b || a == c || a == d || b == c || b == d || c == d)
              {
                continue;
              }
              std::array<Vector, 4> t = { corner(a), corner(b), corner(c), corner(d) };
              const CircumsphereFilter f = filterOf(t);
              const int exact = exactOrientation(t);
              if (exact == 0)
              {
                EXPECT_EQ(f.orientation(), 0);
                continue;
              }
              EXPECT_TRUE(f.orientation() == 0 || f.orientation() == exact);
              if (exact < 0)
              {
                continue;
              }
              for (int e = 0; e < 8; ++e)
              {
                const Vector p = corner(e);
                const int certain = f.sideOfSphere(p.data());
                const int truth = exactSide(t, p);
                if (truth == 0)
                {
                  EXPECT_EQ(certain, 0) << "corner " << e << " of a cube at scale " << scale;
                }
                else
                {
                  EXPECT_TRUE(certain == 0 || certain == truth);
                }
              }
              // A point just outside and just inside the sphere (the
              // cube's centre pushed to the circumradius and a little
              // beyond): exact answer or none.
              const Vector centre = Vector::Constant(shift + 0.5 * scale);
              for (double factor : { 1.0 - 1e-15, 1.0 + 1e-15, 1.0 - 1e-9, 1.0 + 1e-9 })
              {
                const Vector p = centre + factor * (corner(0) - centre);
                const int certain = f.sideOfSphere(p.data());
                EXPECT_TRUE(certain == 0 || certain == exactSide(t, p));
              }
            }
    }
  }
}

// Points near the plane of a face: orientation answered only when certain.
TEST(CircumsphereFilter, OrientationNearAFace)
{
  cvt::RandomGenerator random(5);
  int answered = 0, wrong = 0;
  for (int trial = 0; trial < 400; ++trial)
  {
    const double shift = trial % 2 == 0 ? 0.0 : 100.0;
    std::array<Vector, 4> t;
    for (int i = 0; i < 3; ++i)
    {
      t[i] = Vector::Constant(shift) + Vector(random.uniform(), random.uniform(), random.uniform());
    }
    const Vector normal = (t[1] - t[0]).cross(t[2] - t[0]).normalized();
    const double a = random.uniform(), b = random.uniform() * (1 - a);
    for (double offset : { 0.0, 1e-17, -1e-17, 1e-16, -1e-16, 1e-15, -1e-15, 1e-13, -1e-13, 1e-8 })
    {
      t[3] = t[0] + a * (t[1] - t[0]) + b * (t[2] - t[0]) + offset * normal;
      const int certain = filterOf(t).orientation();
      if (certain != 0)
      {
        ++answered;
        wrong += certain != exactOrientation(t);
      }
    }
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(answered, 400);
}

// Far below the smallest trusted permanent (underflow) and near overflow:
// no answer rather than a wrong one.
TEST(CircumsphereFilter, DefersOnUnderflowAndOverflow)
{
  for (double scale : { 1e-90, 1e-150, 1e80, 1e160 })
  {
    const std::array<Vector, 4> t = { Vector(0, 0, 0), Vector(scale, 0, 0), Vector(0, scale, 0),
      Vector(0, 0, scale) };
    ASSERT_EQ(exactOrientation(t), 1);
    const CircumsphereFilter f = filterOf(t);
    const Vector inside = Vector::Constant(0.25 * scale);
    const int o = f.orientation(), s = f.sideOfSphere(inside.data());
    EXPECT_TRUE(o == 0 || o == 1) << scale;
    EXPECT_TRUE(s == 0 || s == exactSide(t, inside)) << scale;
    if (scale < 1e-60 || scale > 1e60)
    {
      EXPECT_EQ(s, 0) << scale; // the lifted permanent under- or overflows
    }
  }
}
