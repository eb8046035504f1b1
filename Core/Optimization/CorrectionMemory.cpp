#include "Optimization/CorrectionMemory.h"

#include "Common/Errors.h"

#include <cmath>
#include <string>

namespace cvt
{

CorrectionMemory::CorrectionMemory(int capacity, Eigen::Index n)
  : Capacity(capacity)
  , N(n)
  , Newest(capacity - 1)
{
  if (capacity < 1)
  {
    throw InvalidArgumentError(
      "L-BFGS memory (number of correction pairs) must be >= 1, got " + std::to_string(capacity));
  }
  S.reserve(static_cast<std::size_t>(capacity));
  Y.reserve(static_cast<std::size_t>(capacity));
  Rho.assign(static_cast<std::size_t>(capacity), 0.0);
  Gamma.assign(static_cast<std::size_t>(capacity), 0.0);
  R.resize(n);
}

Eigen::VectorXd& CorrectionMemory::slotVector(std::vector<Eigen::VectorXd>& v)
{
  // Slots fill in the order 0, 1, 2, ...: the next one exists already or is
  // the first one not yet allocated.
  const auto index = static_cast<std::size_t>(nextSlot());
  if (index == v.size())
  {
    v.emplace_back(N);
  }
  return v[index];
}

Eigen::VectorXd& CorrectionMemory::nextS()
{
  return slotVector(S);
}

Eigen::VectorXd& CorrectionMemory::nextY()
{
  return slotVector(Y);
}

bool CorrectionMemory::commit()
{
  const auto index = static_cast<std::size_t>(nextSlot());
  if (index >= S.size() || index >= Y.size())
  {
    return false;
  }
  const Eigen::VectorXd& s = S[index];
  const Eigen::VectorXd& y = Y[index];
  const double sy = s.dot(y);
  if (!(sy > CurvatureTolerance * s.norm() * y.norm()) || !std::isfinite(sy))
  {
    return false;
  }
  Newest = nextSlot();
  Rho[index] = 1.0 / sy;
  Count = std::min(Count + 1, Capacity);
  return true;
}

std::size_t CorrectionMemory::slot(int age) const
{
  return static_cast<std::size_t>((Newest - age + Capacity) % Capacity);
}

const Eigen::VectorXd& CorrectionMemory::s(int age) const
{
  return S[slot(age)];
}

const Eigen::VectorXd& CorrectionMemory::y(int age) const
{
  return Y[slot(age)];
}

void CorrectionMemory::direction(
  const Eigen::VectorXd& g, const InitialInverseHessian& h0, Eigen::VectorXd& d)
{
  R = -g;
  for (int age = 0; age < Count; ++age)
  {
    const std::size_t i = slot(age);
    Gamma[i] = Rho[i] * S[i].dot(R);
    R.noalias() -= Gamma[i] * Y[i];
  }
  h0.apply(R, d);
  for (int age = Count - 1; age >= 0; --age)
  {
    const std::size_t i = slot(age);
    const double beta = Rho[i] * Y[i].dot(d);
    d.noalias() += (Gamma[i] - beta) * S[i];
  }
}

} // namespace cvt
