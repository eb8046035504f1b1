// Test-only objectives with known minimisers, for the optimizer tests.
//
// They implement cvt::Objective exactly (closed-form F and gradient), count
// evaluations, remember where they were last evaluated (to check that an
// optimizer leaves the objective's state at its result) and flag any
// evaluation outside their admissible set.
#ifndef CVT_TESTING_ANALYTICOBJECTIVES_H
#define CVT_TESTING_ANALYTICOBJECTIVES_H

#include "Common/Errors.h"
#include "Common/Random.h"
#include "Optimization/Objective.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <vector>

namespace cvt
{
namespace testing
{

/// Bookkeeping shared by the test objectives.
class RecordingObjective : public Objective
{
public:
  long long Evaluations = 0;
  Eigen::VectorXd LastX;         ///< where evaluate() was last called
  bool EvaluatedOutside = false; ///< an evaluation outside the admissible set
  const Eigen::VectorXd& masses() const override { return Masses; }
  const Eigen::VectorXd& centroids() const override { return Centroids; }

protected:
  void noteEvaluation(const Eigen::VectorXd& x)
  {
    ++Evaluations;
    LastX = x;
  }
  Eigen::VectorXd Masses;
  Eigen::VectorXd Centroids;
};

/// Largest t in [0, tMax] with lo <= x + t d <= hi in floating point.
inline double boxStep(
  const Eigen::VectorXd& x, const Eigen::VectorXd& d, double tMax, double lo, double hi)
{
  double t = tMax;
  for (Eigen::Index i = 0; i < x.size(); ++i)
  {
    if (d[i] > 0.0)
    {
      t = std::min(t, (hi - x[i]) / d[i]);
    }
    else if (d[i] < 0.0)
    {
      t = std::min(t, (lo - x[i]) / d[i]);
    }
  }
  t = std::max(t, 0.0);
  // The division rounds: shrink until every coordinate is inside.
  const auto inside = [&](double s) {
    for (Eigen::Index i = 0; i < x.size(); ++i)
    {
      const double v = x[i] + s * d[i];
      if (v < lo || v > hi)
      {
        return false;
      }
    }
    return true;
  };
  while (t > 0.0 && !inside(t))
  {
    t = std::nextafter(t, 0.0);
  }
  return t;
}

/// F(x) = F* + (x - x*)^T A (x - x*) / 2 with A symmetric positive definite,
/// gradient A (x - x*). "Masses" m_i = A_ii / 2, so that the "Lloyd map"
/// c = x - g / (2 m) is the Jacobi iteration, which decreases F when 2 D - A
/// is positive definite (D = diag A). Optionally a box [lo, hi]^N limits the
/// admissible steps, and a deterministic "rounding noise" of a few ulps of
/// F* can be added to F (not to the gradient), as in a sum over many cells.
class QuadraticObjective : public RecordingObjective
{
public:
  QuadraticObjective(Eigen::MatrixXd a, Eigen::VectorXd minimiser, int dimension = 1,
    double minimum = 0.0)
    : A(std::move(a)), XStar(std::move(minimiser)), Dimension(dimension), Minimum(minimum)
  {
    Masses = 0.5 * A.diagonal();
    Centroids = XStar;
  }

  /// A = Q diag(lambda) Q^T with Q a random orthogonal matrix (seeded) and
  /// eigenvalues spread geometrically over [lambdaMin, lambdaMax].
  static Eigen::MatrixXd randomSPD(int n, double lambdaMin, double lambdaMax, std::uint64_t seed)
  {
    RandomGenerator random(seed);
    Eigen::MatrixXd b(n, n);
    for (int j = 0; j < n; ++j)
    {
      for (int i = 0; i < n; ++i)
      {
        b(i, j) = random.uniform(-1.0, 1.0);
      }
    }
    const Eigen::MatrixXd q = Eigen::HouseholderQR<Eigen::MatrixXd>(b).householderQ();
    Eigen::VectorXd lambda(n);
    for (int i = 0; i < n; ++i)
    {
      lambda[i] = n == 1 ? lambdaMin
                         : lambdaMin * std::pow(lambdaMax / lambdaMin, double(i) / double(n - 1));
    }
    Eigen::MatrixXd a = q * lambda.asDiagonal() * q.transpose();
    return 0.5 * (a + a.transpose());
  }

  /// Symmetric, strictly diagonally dominant (so 2 D - A is positive definite).
  static Eigen::MatrixXd diagonallyDominant(int n, std::uint64_t seed)
  {
    RandomGenerator random(seed);
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i)
    {
      for (int j = 0; j < i; ++j)
      {
        a(i, j) = a(j, i) = random.uniform(-1.0, 1.0);
      }
    }
    for (int i = 0; i < n; ++i)
    {
      a(i, i) = a.row(i).cwiseAbs().sum() + random.uniform(0.1, 1.0);
    }
    return a;
  }

  void setBox(double lo, double hi)
  {
    HasBox = true;
    Lo = lo;
    Hi = hi;
  }
  void setNoiseUlps(double ulps) { NoiseUlps = ulps; }
  /// Reports -gradient: the optimizer's "descent" directions then go uphill.
  void setWrongGradientSign(bool wrong) { WrongSign = wrong; }

  int dimension() const override { return Dimension; }
  Eigen::Index numberOfSites() const override { return XStar.size() / Dimension; }
  const Eigen::VectorXd& minimiser() const { return XStar; }
  const Eigen::MatrixXd& matrix() const { return A; }

  using Objective::evaluate;
  double evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& gradient,
    Eigen::SparseMatrix<double>* /*hessian*/) override
  {
    noteEvaluation(x);
    if (HasBox && ((x.array() < Lo).any() || (x.array() > Hi).any()))
    {
      EvaluatedOutside = true;
    }
    const Eigen::VectorXd e = x - XStar;
    gradient = A * e;
    Centroids = x - gradient.cwiseQuotient(2.0 * Masses);
    double f = Minimum + 0.5 * e.dot(gradient);
    if (NoiseUlps > 0.0)
    {
      f += NoiseUlps * std::numeric_limits<double>::epsilon() * std::abs(Minimum) * hash(x);
    }
    if (WrongSign)
    {
      gradient = -gradient;
    }
    return f;
  }

  void lloydMap(const Eigen::VectorXd& /*x*/, Eigen::VectorXd& next) const override
  {
    next = Centroids;
  }

  double admissibleStep(const Eigen::VectorXd& x, const Eigen::VectorXd& d, double tMax) const override
  {
    return HasBox ? boxStep(x, d, tMax, Lo, Hi) : tMax;
  }

private:
  /// A deterministic value in [-1, 1] that depends on every bit of x.
  static double hash(const Eigen::VectorXd& x)
  {
    std::uint64_t h = 1469598103934665603ULL;
    for (Eigen::Index i = 0; i < x.size(); ++i)
    {
      std::uint64_t bits;
      std::memcpy(&bits, &x[i], sizeof bits);
      h = (h ^ bits) * 1099511628211ULL;
      h ^= h >> 29;
    }
    return static_cast<double>(h >> 11) * 0x1.0p-52 - 1.0;
  }

  Eigen::MatrixXd A;
  Eigen::VectorXd XStar;
  int Dimension;
  double Minimum;
  bool HasBox = false;
  double Lo = 0.0;
  double Hi = 0.0;
  double NoiseUlps = 0.0;
  bool WrongSign = false;
};

/// Extended Rosenbrock function, sites of dimension 2:
/// F = sum_i 100 (y_i - x_i^2)^2 + (1 - x_i)^2, minimum 0 at all ones.
class RosenbrockObjective : public RecordingObjective
{
public:
  explicit RosenbrockObjective(Eigen::Index pairs) : Pairs(pairs)
  {
    Masses = Eigen::VectorXd::Ones(pairs);
    Centroids = Eigen::VectorXd::Zero(2 * pairs);
  }
  int dimension() const override { return 2; }
  Eigen::Index numberOfSites() const override { return Pairs; }

  using Objective::evaluate;
  double evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& gradient,
    Eigen::SparseMatrix<double>* /*hessian*/) override
  {
    noteEvaluation(x);
    gradient.resize(x.size());
    double f = 0.0;
    for (Eigen::Index i = 0; i < Pairs; ++i)
    {
      const double u = x[2 * i];
      const double v = x[2 * i + 1];
      const double w = v - u * u;
      f += 100.0 * w * w + (1.0 - u) * (1.0 - u);
      gradient[2 * i] = -400.0 * w * u - 2.0 * (1.0 - u);
      gradient[2 * i + 1] = 200.0 * w;
    }
    Centroids = x - 0.5 * gradient;
    return f;
  }
  void lloydMap(const Eigen::VectorXd& /*x*/, Eigen::VectorXd& next) const override
  {
    next = Centroids;
  }

private:
  Eigen::Index Pairs;
};

/// The 1D CVT energy of n sites in [0, L] with density 1: cell i is the
/// interval between the midpoints to its neighbours, m_i its length, c_i its
/// midpoint, F_i = ((b - x_i)^3 - (a - x_i)^3) / 3. The unique CVT has
/// x_i = (2i - 1) L / (2n) and F = L^3 / (12 n^2). Sites outside [0, L] or
/// coincident make evaluate() throw InvalidSitesError, like the real CVT.
class IntervalCVTObjective : public RecordingObjective
{
public:
  IntervalCVTObjective(Eigen::Index sites, double length) : Sites(sites), Length(length) {}

  int dimension() const override { return 1; }
  Eigen::Index numberOfSites() const override { return Sites; }

  using Objective::evaluate;
  double evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& gradient,
    Eigen::SparseMatrix<double>* /*hessian*/) override
  {
    noteEvaluation(x);
    if ((x.array() < 0.0).any() || (x.array() > Length).any())
    {
      EvaluatedOutside = true;
      throw InvalidSitesError("a site is outside the interval");
    }
    std::vector<Eigen::Index> order(static_cast<std::size_t>(Sites));
    std::iota(order.begin(), order.end(), Eigen::Index(0));
    std::sort(order.begin(), order.end(), [&](Eigen::Index i, Eigen::Index j) {
      return x[i] < x[j] || (x[i] == x[j] && i < j);
    });
    Masses.resize(Sites);
    Centroids.resize(Sites);
    gradient.resize(Sites);
    double f = 0.0;
    for (std::size_t k = 0; k < order.size(); ++k)
    {
      const Eigen::Index i = order[k];
      if (k > 0 && x[order[k - 1]] == x[i])
      {
        throw InvalidSitesError("two sites coincide");
      }
      const double a = k == 0 ? 0.0 : 0.5 * (x[order[k - 1]] + x[i]);
      const double b = k + 1 == order.size() ? Length : 0.5 * (x[i] + x[order[k + 1]]);
      Masses[i] = b - a;
      Centroids[i] = 0.5 * (a + b);
      f += (std::pow(b - x[i], 3) - std::pow(a - x[i], 3)) / 3.0;
      gradient[i] = 2.0 * Masses[i] * (x[i] - Centroids[i]);
    }
    return f;
  }

  void lloydMap(const Eigen::VectorXd& /*x*/, Eigen::VectorXd& next) const override
  {
    next = Centroids;
  }

  double admissibleStep(const Eigen::VectorXd& x, const Eigen::VectorXd& d, double tMax) const override
  {
    return boxStep(x, d, tMax, 0.0, Length);
  }

  Eigen::VectorXd exactCVT() const
  {
    Eigen::VectorXd c(Sites);
    for (Eigen::Index i = 0; i < Sites; ++i)
    {
      c[i] = (2.0 * double(i) + 1.0) * Length / (2.0 * double(Sites));
    }
    return c;
  }
  double exactEnergy() const { return std::pow(Length, 3) / (12.0 * double(Sites * Sites)); }

private:
  Eigen::Index Sites;
  double Length;
};

} // namespace testing
} // namespace cvt

#endif
