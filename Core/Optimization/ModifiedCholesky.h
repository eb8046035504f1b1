// A positive-definite modification of a symmetric sparse matrix, factored.
//
// The CVT Hessian is in general indefinite away from a stable CVT (paper
// §4.1), so Newton's method and the P-L-BFGS preconditioner (§4.3) factor a
// positive-definite Ĥ close to H instead. Two variants:
//
// - ShiftedLDLT (default): the scaled B = S H S, S = diag(w_i)^(-1/2) with
//   w_i = |H e_i| (column norms, as Lin & Moré scale: |b_ij| <= 1 whatever
//   the diagonal, which can be near zero far from a CVT), factored exactly
//   (BlockLDLT: d x d blocks, stops at a failing pivot) as B + tau I with tau = 0 first (H positive
//   definite: Ĥ = H, pure Newton) and else the shift sequence of Nocedal &
//   Wright, Algorithm 3.3 (tau0 = beta, doubled until every LDL^T pivot
//   exceeds PivotTolerance). In the unscaled variables Ĥ = H + tau diag(w_i):
//   since w_i ~ h_ii ~ 2 m_i, a large shift turns the Newton step into the
//   Lloyd step (Iri et al.'s diagonal, paper §4.1), a small one keeps Newton.
//   The shift is capped by the Gershgorin bound of B, where B + tau I is
//   diagonally dominant, so the loop ends after a bounded number of tries;
//   the last successful shift seeds the next factorisation.
//   Fill-reducing ordering: AMD on the graph of the sites (blocks of
//   BlockSize unknowns, the Delaunay graph), 4x cheaper than on the scalar
//   graph for the same fill. The symbolic analysis is reused while the
//   sparsity pattern is unchanged (the Delaunay adjacency near
//   convergence), the ordering while less than 5% of the site graph
//   changed and the fill grew by less than 20%.
// - IncompleteCholesky: Eigen's IncompleteCholesky, the limited-memory
//   method of Lin & Moré 1999 the paper cites (same fill as H per column,
//   its own scaling and diagonal shift doubling). Ĥ^-1 is then only an
//   approximate inverse; the initial shift is raised tenfold when Eigen's
//   ten doublings do not suffice.
//
// Why ShiftedLDLT is the default: measured in Examples/Benchmarks/
// BenchmarkHessian.cpp and recorded in BENCHMARKS.md (cost of assembly +
// factor for 2000 sites, tries on indefinite Hessians, effect on Newton and
// P-L-BFGS). The exact solve is what gives Newton its quadratic rate.
#ifndef CVT_OPTIMIZATION_MODIFIEDCHOLESKY_H
#define CVT_OPTIMIZATION_MODIFIEDCHOLESKY_H

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <memory>

namespace cvt
{

class ModifiedCholesky
{
public:
  enum class Variant
  {
    ShiftedLDLT,       ///< exact LDL^T of the scaled, shifted matrix
    IncompleteCholesky ///< Lin–Moré incomplete Cholesky (Eigen)
  };

  struct Parameters
  {
    /// beta: the first non-zero shift, relative to the (unit) scaled diagonal.
    double InitialShift = 1e-3;
    /// ShiftedLDLT: a pivot of the scaled matrix at or below this counts as
    /// "not positive definite" (B has a unit diagonal, so this is relative).
    double PivotTolerance = 1e-12;
    /// Unknowns per site (the dimension): the ordering is computed on the
    /// graph of blocks of this size. 1, or a size that does not divide the
    /// matrix, orders the scalar graph.
    int BlockSize = 1;
  };

  explicit ModifiedCholesky(Variant variant = Variant::ShiftedLDLT);
  ModifiedCholesky(Variant variant, const Parameters& parameters);
  ~ModifiedCholesky();
  ModifiedCholesky(ModifiedCholesky&&) noexcept;
  ModifiedCholesky& operator=(ModifiedCholesky&&) noexcept;

  Variant variant() const { return Kind; }

  /// Starts afresh with `parameters`: the next factorize() computes a new
  /// ordering and starts its shifts from zero, exactly as on a newly
  /// constructed object, but the workspace stays allocated (on a virtual
  /// machine the page faults of fresh megabyte buffers cost as much as a
  /// factorisation). Throws InvalidArgumentError like the constructor.
  void restart(const Parameters& parameters);

  /// Factors a positive-definite modification of the symmetric matrix h
  /// (both triangles given; only the lower one is read). Throws
  /// InvalidArgumentError for a non-square or empty matrix, NumericalError
  /// for non-finite entries or when no shift makes the factorisation succeed.
  void factorize(const Eigen::SparseMatrix<double>& h);

  bool isFactorized() const { return Factorized; }

  /// d = Ĥ^-1 r. Requires a successful factorize(); r.size() == rows. Uses
  /// an internal buffer: not for concurrent calls on one object.
  void solve(const Eigen::VectorXd& r, Eigen::VectorXd& d) const;

  /// Size of the factored matrix.
  Eigen::Index rows() const { return Rows; }

  /// Statistics of the last factorize().
  struct Statistics
  {
    /// ShiftedLDLT: tau of Ĥ = H + tau diag(|H e_i|) (0: Ĥ = H). The
    /// incomplete variant does not report its internal shift: -1.
    double Shift = 0.0;
    int Attempts = 0;              ///< numeric factorisations tried
    bool ReusedAnalysis = false;   ///< the symbolic analysis was reused
  };
  const Statistics& statistics() const { return Stats; }

private:
  struct Impl;
  Variant Kind;
  Parameters Params;
  std::unique_ptr<Impl> Internals;
  Statistics Stats;
  Eigen::Index Rows = 0;
  bool Factorized = false;
};

} // namespace cvt

#endif
