// The planar restricted Voronoi diagram against independent oracles: the
// partition of the domain, exact CVT grids, finite differences of F and of
// its gradient, and pieces re-joined across the domain partition.
#include "Voronoi/RestrictedVoronoi2D.h"

#include "Common/Errors.h"
#include "PlanarDomains.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <Eigen/Dense>

#include <cmath>

namespace
{
using namespace cvt;
using namespace cvt::testing;

double energyAt(RestrictedVoronoi2D& rvd, const Eigen::VectorXd& x)
{
  rvd.compute(x);
  return rvd.energy();
}

// Central differences of F, step h.
Eigen::VectorXd finiteDifferenceGradient(RestrictedVoronoi2D& rvd, Eigen::VectorXd x, double h)
{
  Eigen::VectorXd g(x.size());
  for (Eigen::Index k = 0; k < x.size(); ++k)
  {
    const double xk = x[k];
    x[k] = xk + h;
    const double fp = energyAt(rvd, x);
    x[k] = xk - h;
    const double fm = energyAt(rvd, x);
    x[k] = xk;
    g[k] = (fp - fm) / (2.0 * h);
  }
  return g;
}

/// Central differences of the gradient, column by column.
Eigen::MatrixXd finiteDifferenceHessian(RestrictedVoronoi2D& rvd, Eigen::VectorXd x, double h)
{
  Eigen::MatrixXd fd(x.size(), x.size());
  Eigen::VectorXd gp, gm;
  for (Eigen::Index k = 0; k < x.size(); ++k)
  {
    const double xk = x[k];
    x[k] = xk + h;
    rvd.compute(x);
    rvd.gradient(gp);
    x[k] = xk - h;
    rvd.compute(x);
    rvd.gradient(gm);
    x[k] = xk;
    fd.col(k) = (gp - gm) / (2.0 * h);
  }
  return fd;
}

double relativeGradientError(RestrictedVoronoi2D& rvd, const Eigen::VectorXd& x, double h)
{
  rvd.compute(x);
  Eigen::VectorXd g;
  rvd.gradient(g);
  const Eigen::VectorXd fd = finiteDifferenceGradient(rvd, x, h);
  return (g - fd).norm() / g.norm();
}

struct DensityCase
{
  const char* Name;
  Density Rho;
};

// Piecewise-linear values 1 + x^2 + 0.5 y at the triangulation vertices.
Density piecewiseLinearOn(const PolygonDomain& domain)
{
  std::vector<double> values;
  for (const Point2& v : domain.triangulationVertices())
  {
    values.push_back(1.0 + v.x() * v.x() + 0.5 * std::abs(v.y()));
  }
  return Density::piecewiseLinear(values);
}

std::vector<DensityCase> densitiesFor(const PolygonDomain& domain)
{
  return { { "constant", Density::constant(2.0) },
    { "piecewise linear", piecewiseLinearOn(domain) },
    // Quadrature error enters the comparison with F: 40 cells of Example 4's
    // density (width ~0.2) need 4^3 sub-triangles for 1e-6.
    { "Example 4 function", Density::function(exampleFourDensity, 3) } };
}
} // namespace

TEST(RestrictedVoronoi2D, MassesPartitionTheDomain)
{
  const std::vector<std::pair<PolygonDomain, double>> domains = { { unitSquare(), 1.0 },
    { exampleThreeOctagon(), 2.0 * std::sqrt(2.0) * 4.0 }, // octagon of circumradius r: 2 sqrt(2) r^2
    { squareWithTwoHoles(), squareWithTwoHolesArea }, { comb(), combArea } };
  for (std::size_t d = 0; d < domains.size(); ++d)
  {
    const PolygonDomain& domain = domains[d].first;
    const double area = domains[d].second;
    for (int n : { 1, 7, 300 })
    {
      RestrictedVoronoi2D rvd(domain, Density());
      rvd.compute(uniformSites(domain, n, 10 + n));
      EXPECT_NEAR(rvd.masses().sum(), area, 1e-12 * area) << "domain " << d << " n " << n;
      EXPECT_GE(rvd.masses().minCoeff(), 0.0);
      EXPECT_NEAR(rvd.energies().sum(), rvd.energy(), 1e-14 * rvd.energy());
    }
  }
}

TEST(RestrictedVoronoi2D, PiecewiseLinearMassEqualsIntegralOverTriangulation)
{
  const PolygonDomain domain = squareWithTwoHoles();
  const Density rho = piecewiseLinearOn(domain);
  double expected = 0.0;
  const auto& v = domain.triangulationVertices();
  for (const auto& t : domain.triangles())
  {
    const double area = 0.5 * std::abs((v[t[1]] - v[t[0]]).x() * (v[t[2]] - v[t[0]]).y() -
                                       (v[t[1]] - v[t[0]]).y() * (v[t[2]] - v[t[0]]).x());
    expected += area *
      (rho.vertexValues()[t[0]] + rho.vertexValues()[t[1]] + rho.vertexValues()[t[2]]) / 3.0;
  }
  RestrictedVoronoi2D rvd(domain, rho);
  rvd.compute(uniformSites(domain, 200, 3));
  EXPECT_NEAR(rvd.masses().sum(), expected, 1e-12 * expected);
}

TEST(RestrictedVoronoi2D, GridIsAnExactCVT)
{
  // k x k sites at square cell centres: every cell is a square of side 1/k,
  // F = A^2 / (6 n) and grad F = 0; the sites are co-circular by fours.
  for (int k : { 2, 5, 16 })
  {
    const int n = k * k;
    RestrictedVoronoi2D rvd(unitSquare(), Density());
    rvd.compute(gridSites(k));
    EXPECT_NEAR(rvd.energy(), 1.0 / (6.0 * n), 1e-15) << "k = " << k;
    Eigen::VectorXd g;
    rvd.gradient(g);
    EXPECT_LT(g.norm(), 1e-15) << "k = " << k;
    EXPECT_NEAR(rvd.masses().maxCoeff(), 1.0 / n, 1e-15);
    EXPECT_NEAR(rvd.masses().minCoeff(), 1.0 / n, 1e-15);
  }
}

TEST(RestrictedVoronoi2D, GradientMatchesFiniteDifferences)
{
  const std::vector<std::pair<const char*, PolygonDomain>> domains = {
    { "octagon", exampleThreeOctagon() }, { "two holes", squareWithTwoHoles() },
    { "comb", comb() } };
  for (const auto& [name, domain] : domains)
  {
    for (const DensityCase& density : densitiesFor(domain))
    {
      RestrictedVoronoi2D rvd(domain, density.Rho);
      const Eigen::VectorXd x = uniformSites(domain, 40, 99);
      const double scale = (domain.upperCorner() - domain.lowerCorner()).norm();
      EXPECT_LT(relativeGradientError(rvd, x, 1e-6 * scale), 1e-6)
        << name << ", " << density.Name;
    }
  }
}

TEST(RestrictedVoronoi2D, HessianMatchesFiniteDifferencesOfTheGradient)
{
  const std::vector<std::pair<const char*, PolygonDomain>> domains = {
    { "octagon", exampleThreeOctagon() }, { "comb", comb() } };
  for (const auto& [name, domain] : domains)
  {
    for (const DensityCase& density : densitiesFor(domain))
    {
      RestrictedVoronoi2D rvd(domain, density.Rho);
      Eigen::VectorXd x = uniformSites(domain, 25, 5);
      rvd.compute(x, true);
      const Eigen::MatrixXd h = Eigen::MatrixXd(rvd.hessian());
      const double step = 1e-6 * (domain.upperCorner() - domain.lowerCorner()).norm();
      const Eigen::MatrixXd fd = finiteDifferenceHessian(rvd, x, step);
      EXPECT_LT((h - fd).norm() / h.norm(), 1e-5) << name << ", " << density.Name;
      EXPECT_LT((h - h.transpose()).norm(), 1e-12 * h.norm());
    }
  }
}

TEST(RestrictedVoronoi2D, HessianIntoTheCallersMatrixWithACellOfManyFacets)
{
  // A site surrounded by 16 others: its cell has more facets than the
  // diagram keeps in place per site (12), so its blocks take the overflow
  // path. compute(x, h) must give the very matrix of compute(x, true), into
  // a matrix that already holds other contents, and match finite
  // differences of the gradient.
  const PolygonDomain domain = exampleThreeOctagon();
  const int ring = 16;
  Eigen::VectorXd x(2 * (1 + 2 * ring));
  x[0] = 0.013;
  x[1] = -0.021;
  for (int k = 0; k < ring; ++k)
  {
    const double angle = 2.0 * 3.14159265358979 * (k + 0.1 * std::sin(3.0 * k)) / ring;
    const double inner = 0.6 + 0.02 * std::cos(5.0 * k);
    x[2 + 2 * k] = inner * std::cos(angle);
    x[3 + 2 * k] = inner * std::sin(angle);
    x[2 + 2 * (ring + k)] = 1.3 * std::cos(angle + 0.2);
    x[3 + 2 * (ring + k)] = 1.3 * std::sin(angle + 0.2);
  }
  RestrictedVoronoi2D rvd(domain, Density());
  rvd.compute(x);
  for (const auto& piece : rvd.cellPieces())
  {
    if (piece.Site == 0)
    {
      ASSERT_GT(piece.Vertices.size(), 12u); // the overflow path is exercised
    }
  }
  rvd.compute(x, true);
  const Eigen::SparseMatrix<double> reference = rvd.hessian();
  Eigen::SparseMatrix<double> h(3, 3);
  h.insert(1, 2) = 7.0;
  rvd.compute(x, h);
  EXPECT_EQ(rvd.hessian().nonZeros(), 0);
  ASSERT_EQ(h.rows(), reference.rows());
  ASSERT_EQ(h.nonZeros(), reference.nonZeros());
  EXPECT_EQ(Eigen::MatrixXd(h - reference).cwiseAbs().maxCoeff(), 0.0);

  const double step = 1e-6 * (domain.upperCorner() - domain.lowerCorner()).norm();
  const Eigen::MatrixXd fd = finiteDifferenceHessian(rvd, x, step);
  const Eigen::MatrixXd dense(h);
  EXPECT_LT((dense - fd).norm() / dense.norm(), 1e-5);
  // The centre's row holds all 16 neighbours.
  int centreNeighbours = 0;
  for (int j = 1; j <= ring; ++j)
  {
    centreNeighbours += dense.block(0, 2 * j, 2, 2).norm() > 0.0 ? 1 : 0;
  }
  EXPECT_EQ(centreNeighbours, ring);
}

TEST(RestrictedVoronoi2D, PiecesCoverTheDomainAndAreRejoined)
{
  // A convex 40-gon is split into several convex parts (at most 16 vertices
  // each), yet every cell meets it in one piece: merging must undo the split.
  const PolygonDomain polygon({ regularPolygonLoop(40, 1.0) });
  ASSERT_GT(polygon.convexParts().size(), 1u);
  RestrictedVoronoi2D rvd(polygon, Density());
  const int n = 400;
  rvd.compute(uniformSites(polygon, n, 8));
  const auto pieces = rvd.cellPieces();
  EXPECT_EQ(pieces.size(), static_cast<std::size_t>(n));
  double total = 0.0;
  for (const auto& piece : pieces)
  {
    EXPECT_NEAR(shoelaceArea(piece.Vertices), piece.Mass, 1e-13);
    total += piece.Mass;
  }
  EXPECT_NEAR(total, polygon.area(), 1e-12);

  // In the comb cells fall apart; pieces still partition it, per site too.
  const PolygonDomain c = comb();
  RestrictedVoronoi2D combRvd(c, Density());
  combRvd.compute(uniformSites(c, 12, 4));
  const auto combPieces = combRvd.cellPieces();
  EXPECT_GT(combPieces.size(), 12u);
  Eigen::VectorXd perSite = Eigen::VectorXd::Zero(12);
  for (const auto& piece : combPieces)
  {
    EXPECT_GT(shoelaceArea(piece.Vertices), 0.0);
    perSite[piece.Site] += piece.Mass;
  }
  EXPECT_LT((perSite - combRvd.masses()).norm(), 1e-13);
}

TEST(RestrictedVoronoi2D, DeterministicAcrossRunsAndThreadCounts)
{
  const PolygonDomain domain = squareWithTwoHoles();
  const Eigen::VectorXd x = uniformSites(domain, 3000, 21);
  Eigen::VectorXd g1, g2;
  double f1, f2;
  {
    tbb::global_control serial(tbb::global_control::max_allowed_parallelism, 1);
    RestrictedVoronoi2D rvd(domain, Density());
    rvd.compute(x);
    f1 = rvd.energy();
    rvd.gradient(g1);
  }
  {
    RestrictedVoronoi2D rvd(domain, Density());
    rvd.compute(x);
    f2 = rvd.energy();
    rvd.gradient(g2);
  }
  EXPECT_EQ(f1, f2);
  EXPECT_TRUE(g1 == g2);
}

TEST(RestrictedVoronoi2D, RepairedTriangulationGivesTheSameDiagram)
{
  const PolygonDomain domain = exampleThreeOctagon();
  Eigen::VectorXd x = uniformSites(domain, 500, 2);
  RestrictedVoronoi2D kept(domain, Density());
  kept.compute(x);
  RandomGenerator rng(3);
  for (int step = 0; step < 10; ++step)
  {
    for (Eigen::Index k = 0; k < x.size(); ++k)
    {
      x[k] *= 1.0 + 1e-3 * (rng.uniform() - 0.5);
    }
    kept.compute(x);
    RestrictedVoronoi2D fresh(domain, Density());
    fresh.compute(x);
    EXPECT_LT((kept.masses() - fresh.masses()).norm(), 1e-13);
    EXPECT_NEAR(kept.energy(), fresh.energy(), 1e-14);
  }
  EXPECT_GT(kept.statistics().Repairs, 0);
}

TEST(RestrictedVoronoi2D, RejectsBadSites)
{
  RestrictedVoronoi2D rvd(unitSquare(), Density());
  Eigen::VectorXd x = gridSites(3);
  x[4] = x[0];
  x[5] = x[1];
  EXPECT_THROW(rvd.compute(x), InvalidSitesError);
  EXPECT_THROW(rvd.compute(Eigen::VectorXd()), InvalidSitesError);
  x = gridSites(3);
  x[3] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(rvd.compute(x), InvalidSitesError);
}

TEST(RestrictedVoronoi2D, SitesOutsideTheDomainStillPartitionIt)
{
  // Optimizers keep sites inside, but the diagram itself must not depend on it.
  Eigen::VectorXd x(6);
  x << 0.5, 0.5, 1.5, 0.5, -3.0, 4.0;
  RestrictedVoronoi2D rvd(unitSquare(), Density());
  rvd.compute(x);
  EXPECT_NEAR(rvd.masses().sum(), 1.0, 1e-14);
  EXPECT_EQ(rvd.masses()[2], 0.0);
}

TEST(RestrictedVoronoi2D, NonPositiveDensityFunctionIsReported)
{
  RestrictedVoronoi2D rvd(unitSquare(),
    Density::function([](const Eigen::Vector3d& p) { return p.x() - 0.5; }));
  EXPECT_THROW(rvd.compute(gridSites(3)), InvalidDensityError);
}
