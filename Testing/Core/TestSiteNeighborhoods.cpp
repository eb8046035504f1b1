// SiteNeighborhoods: the guarantee (every site within the guaranteed radius
// is listed, in order of distance) after builds and moves, against brute force.
#include "Common/Errors.h"
#include "Common/Random.h"
#include "Voronoi/SiteNeighborhoods.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace cvt;

namespace
{
void expectGuarantee(const SiteNeighborhoods& lists, const std::vector<Eigen::Vector3d>& x)
{
  const int n = static_cast<int>(x.size());
  for (int i = 0; i < n; ++i)
  {
    std::vector<char> listed(static_cast<std::size_t>(n), 0);
    for (int e = lists.begin(i); e < lists.end(i); ++e)
    {
      listed[lists.site(e)] = 1;
      EXPECT_DOUBLE_EQ(lists.distance2(e), (x[lists.site(e)] - x[i]).squaredNorm());
      if (e > lists.begin(i))
      {
        EXPECT_LE(lists.distance2(e - 1), lists.distance2(e));
      }
    }
    EXPECT_FALSE(listed[i]) << "a site lists itself";
    for (int j = 0; j < n; ++j)
    {
      if (j != i && (x[j] - x[i]).squaredNorm() <= lists.guaranteed2(i))
      {
        EXPECT_TRUE(listed[j]) << "site " << j << " within the guaranteed radius of " << i;
      }
    }
  }
}
} // namespace

TEST(SiteNeighborhoods, GuaranteeHoldsAfterBuildAndMoves)
{
  RandomGenerator random(3);
  const int n = 400;
  std::vector<Eigen::Vector3d> x(n);
  for (Eigen::Vector3d& p : x)
  {
    // Points on a unit sphere: a surface sampling.
    p = Eigen::Vector3d(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1)).normalized();
  }
  SiteNeighborhoods lists;
  EXPECT_FALSE(lists.built(n));
  std::vector<double> radius2(n, 0.04);
  radius2[7] = 0.5; // one site asks for more
  lists.build(x, radius2, 8);
  EXPECT_TRUE(lists.built(n));
  EXPECT_GE(lists.guaranteed2(7), 0.5);
  for (int i = 0; i < n; ++i)
  {
    EXPECT_GE(lists.end(i) - lists.begin(i), 8);
  }
  expectGuarantee(lists, x);
  for (int step = 0; step < 6; ++step)
  {
    for (Eigen::Vector3d& p : x)
    {
      p += 0.01 * Eigen::Vector3d(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1));
    }
    lists.update(x);
    expectGuarantee(lists, x);
    // Renew a few lists (with a larger reach for one): the others keep theirs.
    const std::vector<int> renew = { step, 50 + step, 7 };
    radius2[7] = 0.6;
    const double before = lists.guaranteed2(123);
    lists.rebuild(x, renew, radius2, 8);
    EXPECT_EQ(lists.guaranteed2(123), before);
    EXPECT_GE(lists.guaranteed2(7), 0.6);
    expectGuarantee(lists, x);
  }
  EXPECT_EQ(lists.listsBuilt(), n + 6 * 3);
}

TEST(SiteNeighborhoods, SmallSetsListEveryoneAndCoincidencesAreErrors)
{
  std::vector<Eigen::Vector3d> x = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 2, 0 } };
  SiteNeighborhoods lists;
  lists.build(x, { 0.0, 0.0, 0.0 }, 12);
  for (int i = 0; i < 3; ++i)
  {
    EXPECT_EQ(lists.end(i) - lists.begin(i), 2);
    EXPECT_TRUE(std::isinf(lists.guaranteed2(i)));
  }
  x.push_back(x[1]);
  EXPECT_THROW(lists.build(x, { 0.0, 0.0, 0.0, 0.0 }, 12), InvalidSitesError);
  std::vector<Eigen::Vector3d> y = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 2, 0 } };
  lists.build(y, { 0.0, 0.0, 0.0 }, 12);
  y[2] = y[0];
  EXPECT_THROW(lists.update(y), InvalidSitesError);
}

TEST(SiteNeighborhoods, CoincidentSitesLeaveTheListsAsTheyWere)
{
  // An optimizer's rejected trial (two sites moved onto one point) must
  // leave lists that still serve the positions before it.
  RandomGenerator random(5);
  const int n = 300;
  std::vector<Eigen::Vector3d> x(n);
  for (Eigen::Vector3d& p : x)
  {
    p = Eigen::Vector3d(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1)).normalized();
  }
  SiteNeighborhoods lists;
  lists.build(x, std::vector<double>(n, 0.05), 8);
  std::vector<Eigen::Vector3d> moved = x;
  for (Eigen::Vector3d& p : moved)
  {
    p += 0.01 * Eigen::Vector3d(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1));
  }
  lists.update(moved);
  std::vector<int> sites(lists.sites(), lists.sites() + lists.end(n - 1));
  std::vector<double> distances(lists.distances2(), lists.distances2() + lists.end(n - 1));
  std::vector<double> guarantees(n);
  for (int i = 0; i < n; ++i)
  {
    guarantees[i] = lists.guaranteed2(i);
  }
  // Site 17 onto its nearest neighbour, everyone else moved on.
  std::vector<Eigen::Vector3d> trial = moved;
  for (Eigen::Vector3d& p : trial)
  {
    p += 0.01 * Eigen::Vector3d(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1));
  }
  trial[17] = trial[lists.site(lists.begin(17))];
  EXPECT_THROW(lists.update(trial), InvalidSitesError);
  EXPECT_TRUE(lists.positions() == moved);
  for (int i = 0; i < n; ++i)
  {
    EXPECT_EQ(lists.guaranteed2(i), guarantees[i]) << "site " << i;
  }
  EXPECT_TRUE(std::equal(sites.begin(), sites.end(), lists.sites()));
  EXPECT_TRUE(std::equal(distances.begin(), distances.end(), lists.distances2()));
  expectGuarantee(lists, moved);
}
