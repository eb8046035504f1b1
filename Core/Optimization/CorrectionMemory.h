// The limited memory of L-BFGS: the M newest correction pairs and the
// two-loop recursion that applies their BFGS updates (paper §4.2).
//
// With s_i = x_{i+1} - x_i, y_i = g_{i+1} - g_i, rho_i = 1 / (y_i^T s_i) and
// V_i = I - rho_i y_i s_i^T, the inverse-Hessian estimate is
//   H = V_k^T ... V_{k-m+1}^T H0 V_{k-m+1} ... V_k + (terms rho_i s_i s_i^T),
// applied to a vector in O(M n) without forming H. Pairs live in a ring
// buffer of 2 M vectors in one allocation, made at construction and reused:
// an iteration allocates nothing. The allocation is in huge pages when it is
// large (Common/HugePageAllocator.h): 2 M vectors of 32 KB each (M = 20,
// 2000 planar sites) first touched in 4 KB pages cost ~320 page faults, at
// ~13 us each on a virtual machine as much as the two-loop of 40 iterations.
#ifndef CVT_OPTIMIZATION_CORRECTIONMEMORY_H
#define CVT_OPTIMIZATION_CORRECTIONMEMORY_H

#include "Common/HugePageAllocator.h"
#include "Optimization/InitialInverseHessian.h"

#include <Eigen/Core>

#include <vector>

namespace cvt
{

class CorrectionMemory
{
public:
  /// Keeps up to `capacity` >= 1 pairs of vectors of size n.
  CorrectionMemory(int capacity, Eigen::Index n);

  int capacity() const { return Capacity; }
  /// Size n of each vector.
  Eigen::Index dimension() const { return N; }
  int size() const { return Count; }
  bool empty() const { return Count == 0; }
  /// Forgets all pairs (keeps the storage).
  void clear() { Count = 0; }
  /// As newly constructed (no pairs, the ring starts at slot 0), keeping
  /// the storage: an optimizer reuses one memory for its runs.
  void reset()
  {
    Count = 0;
    Newest = Capacity - 1;
  }

  /// A vector of the ring (size n, a view into the memory's storage; 16-byte
  /// aligned, as an Eigen::VectorXd, so that the two-loop's loads are too).
  using Vector = Eigen::Map<Eigen::VectorXd, Eigen::Aligned16>;
  using ConstVector = Eigen::Map<const Eigen::VectorXd, Eigen::Aligned16>;

  /// Storage for the next pair, to be filled by the caller; it overwrites
  /// the oldest pair once the memory is full, and joins the memory only
  /// through commit().
  Vector nextS();
  Vector nextY();

  /// Stores the pair written to nextS()/nextY() if it carries curvature,
  /// s^T y > CurvatureTolerance |s| |y|; else drops it (returns false). Below
  /// that the BFGS update loses positive definiteness or is ill-conditioned;
  /// the test is scale-free (the cosine of the angle between s and y).
  bool commit();
  static constexpr double CurvatureTolerance = 1e-10;

  /// Pair by age, 0 = newest, size() - 1 = oldest.
  ConstVector s(int age) const;
  ConstVector y(int age) const;

  /// d = -H g by the two-loop recursion (paper §4.2, which numbers the pairs
  /// from the oldest, i = 0): r = -g; from newest to oldest gamma_i =
  /// rho_i s_i^T r, r -= gamma_i y_i; d = H0 r; from oldest to newest
  /// d += s_i (gamma_i - rho_i y_i^T d). `d` must not alias `g`.
  void direction(const Eigen::VectorXd& g, const InitialInverseHessian& h0, Eigen::VectorXd& d);

private:
  int nextSlot() const { return (Newest + 1) % Capacity; }
  std::size_t slot(int age) const;
  // Vector `index` of the storage: s of slot i is 2 i, y is 2 i + 1.
  double* vector(std::size_t index) { return Storage.data() + index * Stride; }
  const double* vector(std::size_t index) const { return Storage.data() + index * Stride; }

  int Capacity;
  Eigen::Index N;
  int Count = 0;
  int Newest;
  // Distance between vectors: n rounded up to whole cache lines (the
  // storage starts 16-byte aligned: operator new, or a 2 MB mapping).
  std::size_t Stride;
  HugePageVector<double> Storage;
  std::vector<double> Rho;
  std::vector<double> Gamma;
  Eigen::VectorXd R;
};

} // namespace cvt

#endif
