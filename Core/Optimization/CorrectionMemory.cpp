#include "Optimization/CorrectionMemory.h"

#include "Common/Errors.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace cvt
{
static_assert(__STDCPP_DEFAULT_NEW_ALIGNMENT__ >= 16,
  "CorrectionMemory's aligned vector views need 16-byte aligned operator new");

CorrectionMemory::CorrectionMemory(int capacity, Eigen::Index n)
  : Capacity(capacity)
  , N(n)
  , Newest(capacity - 1)
  , Stride((static_cast<std::size_t>(std::max<Eigen::Index>(n, 0)) + 7) / 8 * 8)
{
  if (capacity < 1)
  {
    throw InvalidArgumentError(
      "L-BFGS memory (number of correction pairs) must be >= 1, got " + std::to_string(capacity));
  }
  Storage.resize(2 * static_cast<std::size_t>(capacity) * Stride);
  Rho.assign(static_cast<std::size_t>(capacity), 0.0);
  Gamma.assign(static_cast<std::size_t>(capacity), 0.0);
  R.resize(n);
}

CorrectionMemory::Vector CorrectionMemory::nextS()
{
  return Vector(vector(2 * static_cast<std::size_t>(nextSlot())), N);
}

CorrectionMemory::Vector CorrectionMemory::nextY()
{
  return Vector(vector(2 * static_cast<std::size_t>(nextSlot()) + 1), N);
}

bool CorrectionMemory::commit()
{
  const auto index = static_cast<std::size_t>(nextSlot());
  const ConstVector s(vector(2 * index), N);
  const ConstVector y(vector(2 * index + 1), N);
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

CorrectionMemory::ConstVector CorrectionMemory::s(int age) const
{
  return ConstVector(vector(2 * slot(age)), N);
}

CorrectionMemory::ConstVector CorrectionMemory::y(int age) const
{
  return ConstVector(vector(2 * slot(age) + 1), N);
}

void CorrectionMemory::direction(
  const Eigen::VectorXd& g, const InitialInverseHessian& h0, Eigen::VectorXd& d)
{
  R = -g;
  for (int age = 0; age < Count; ++age)
  {
    const std::size_t i = slot(age);
    Gamma[i] = Rho[i] * ConstVector(vector(2 * i), N).dot(R);
    R.noalias() -= Gamma[i] * ConstVector(vector(2 * i + 1), N);
  }
  h0.apply(R, d);
  for (int age = Count - 1; age >= 0; --age)
  {
    const std::size_t i = slot(age);
    const double beta = Rho[i] * ConstVector(vector(2 * i + 1), N).dot(d);
    d.noalias() += (Gamma[i] - beta) * ConstVector(vector(2 * i), N);
  }
}

} // namespace cvt
