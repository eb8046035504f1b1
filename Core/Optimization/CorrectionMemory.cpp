#include "Optimization/CorrectionMemory.h"

#include "Common/Errors.h"

#include <algorithm>
#ifdef __SSE2__
#include <emmintrin.h>
#endif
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

namespace
{
// One sweep of the two-loop recursion: r[j] <- update(r[j]) for every j,
// and the dot product w . r of the updated r, where the unfused loop read
// r twice (an axpy, then the next pair's dot). The sums run in the order of
// Eigen 3.4's vectorised dot (two 2-double accumulators over blocks of 4,
// then the odd packet, then the leftover scalar; Eigen/src/Core/Redux.h),
// so that the directions, and so the iterates, are the same to the last bit
// as with `w.dot(r)` (TestCorrectionMemory checks it). No FMA: SSE2 only,
// a product and a sum each rounded, as Eigen does without -mfma. Written
// here because Eigen evaluates an update and a reduction in separate passes.
template <typename Update>
double updateThenDot(double* r, const double* w, Eigen::Index n, const Update& shared)
{
  // A local copy: the stores into r cannot reach it, so its scalar and
  // pointer stay in registers (the shared one would be reloaded per packet).
  const Update update = shared;
  if (n <= 0)
  {
    return 0.0;
  }
  if (n == 1)
  {
    r[0] = update.scalar(r[0], 0);
    return w[0] * r[0];
  }
  const Eigen::Index packets2 = n / 4 * 4; // covered by the two accumulators
  const Eigen::Index packets = n / 2 * 2;
#ifdef __SSE2__
  const auto step = [&](Eigen::Index j) {
    const __m128d v = update.packet(_mm_loadu_pd(r + j), j);
    _mm_storeu_pd(r + j, v);
    return _mm_mul_pd(_mm_loadu_pd(w + j), v);
  };
  __m128d sum0 = step(0);
  if (packets > 2)
  {
    __m128d sum1 = step(2);
    for (Eigen::Index j = 4; j < packets2; j += 4)
    {
      sum0 = _mm_add_pd(sum0, step(j));
      sum1 = _mm_add_pd(sum1, step(j + 2));
    }
    sum0 = _mm_add_pd(sum0, sum1);
    if (packets > packets2)
    {
      sum0 = _mm_add_pd(sum0, step(packets2));
    }
  }
  double result = _mm_cvtsd_f64(_mm_add_sd(sum0, _mm_unpackhi_pd(sum0, sum0)));
#else
  // The same order with scalars: lanes (a0, a1) and (b0, b1).
  const auto step = [&](Eigen::Index j) {
    r[j] = update.scalar(r[j], j);
    return w[j] * r[j];
  };
  double a0 = step(0), a1 = step(1);
  if (packets > 2)
  {
    double b0 = step(2), b1 = step(3);
    for (Eigen::Index j = 4; j < packets2; j += 4)
    {
      a0 += step(j);
      a1 += step(j + 1);
      b0 += step(j + 2);
      b1 += step(j + 3);
    }
    a0 += b0;
    a1 += b1;
    if (packets > packets2)
    {
      a0 += step(packets2);
      a1 += step(packets2 + 1);
    }
  }
  double result = a0 + a1;
#endif
  for (Eigen::Index j = packets; j < n; ++j)
  {
    r[j] = update.scalar(r[j], j);
    result += w[j] * r[j];
  }
  return result;
}

// r = -g (exact negation).
struct Negate
{
  const double* G;
#ifdef __SSE2__
  __m128d packet(__m128d, Eigen::Index j) const
  {
    return _mm_xor_pd(_mm_loadu_pd(G + j), _mm_set1_pd(-0.0));
  }
#endif
  double scalar(double, Eigen::Index j) const { return -G[j]; }
};

// r = r + c v (Eigen's r -= gamma y is r - (gamma y), the same bits as
// r + (-gamma) y: negation is exact).
struct AddScaled
{
  AddScaled(double c, const double* v)
    : C(c)
    , V(v)
#ifdef __SSE2__
    , Packet(_mm_set1_pd(c))
#endif
  {
  }
  double C;
  const double* V;
#ifdef __SSE2__
  __m128d Packet;
  __m128d packet(__m128d r, Eigen::Index j) const
  {
    return _mm_add_pd(r, _mm_mul_pd(Packet, _mm_loadu_pd(V + j)));
  }
#endif
  double scalar(double r, Eigen::Index j) const { return r + C * V[j]; }
};
} // namespace

void CorrectionMemory::direction(
  const Eigen::VectorXd& g, const InitialInverseHessian& h0, Eigen::VectorXd& d)
{
  // First loop, newest to oldest: gamma_i = rho_i s_i^T r, r -= gamma_i y_i;
  // each sweep updates r and takes the next (older) pair's dot.
  R.resize(N);
  double* const r = R.data();
  if (Count == 0)
  {
    R = -g;
  }
  else
  {
    std::size_t i = slot(0);
    double dot = updateThenDot(r, vector(2 * i), N, Negate{ g.data() });
    for (int age = 0; age < Count; ++age)
    {
      Gamma[i] = Rho[i] * dot;
      const double* const y = vector(2 * i + 1);
      if (age + 1 < Count)
      {
        const std::size_t older = slot(age + 1);
        dot = updateThenDot(r, vector(2 * older), N, AddScaled(-Gamma[i], y));
        i = older;
      }
      else
      {
        R.noalias() -= Gamma[i] * ConstVector(y, N);
      }
    }
  }
  h0.apply(R, d);
  if (Count == 0)
  {
    return;
  }
  // Second loop, oldest to newest: beta_i = rho_i y_i^T d,
  // d += (gamma_i - beta_i) s_i; each sweep updates d and takes the next
  // (newer) pair's dot.
  std::size_t i = slot(Count - 1);
  double dot = ConstVector(vector(2 * i + 1), N).dot(d);
  for (int age = Count - 1; age >= 0; --age)
  {
    const double beta = Rho[i] * dot;
    const double* const s = vector(2 * i);
    if (age > 0)
    {
      const std::size_t newer = slot(age - 1);
      dot = updateThenDot(d.data(), vector(2 * newer + 1), N, AddScaled(Gamma[i] - beta, s));
      i = newer;
    }
    else
    {
      d.noalias() += (Gamma[i] - beta) * ConstVector(s, N);
    }
  }
}

} // namespace cvt
