#include "Voronoi/ConvexCellKernels.h"

#include <algorithm>
#include <array>
#include <cmath>

#ifdef __SSE2__
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define CVT_CONVEXCELL_AVX 1
#endif

namespace cvt
{
namespace
{

int signPassPortable(const VertexSlots& in, const double plane[3], double offset, double snap,
  double* __restrict side, int* __restrict conflicts)
{
  int count = 0;
  for (int t = 0; t < in.Count; ++t)
  {
    side[t] = plane[0] * in.X[t] + plane[1] * in.Y[t] + plane[2] * in.Z[t] - offset;
    conflicts[count] = t;
    count += side[t] > snap;
  }
  return count;
}

double squaredRadiusPortable(const VertexSlots& in)
{
  double r = 0.0;
  for (int t = 0; t < in.Count; ++t)
  {
    const double d = in.X[t] * in.X[t] + in.Y[t] * in.Y[t] + in.Z[t] * in.Z[t];
    r = d > r ? d : r; // NaN never wins
  }
  return r;
}

#ifdef __SSE2__
int signPassSSE2(const VertexSlots& in, const double plane[3], double offset, double snap,
  double* __restrict side, int* __restrict conflicts)
{
  const __m128d vx = _mm_set1_pd(plane[0]), vy = _mm_set1_pd(plane[1]), vz = _mm_set1_pd(plane[2]),
                vh = _mm_set1_pd(offset), vs = _mm_set1_pd(snap);
  int count = 0;
  for (int t = 0; t < in.Count; t += 2)
  {
    const __m128d d = _mm_sub_pd(_mm_add_pd(_mm_add_pd(_mm_mul_pd(vx, _mm_loadu_pd(in.X + t)),
                                              _mm_mul_pd(vy, _mm_loadu_pd(in.Y + t))),
                                   _mm_mul_pd(vz, _mm_loadu_pd(in.Z + t))),
      vh);
    _mm_storeu_pd(side + t, d);
    int beyond = _mm_movemask_pd(_mm_cmpgt_pd(d, vs));
    while (beyond != 0)
    {
      conflicts[count++] = t + __builtin_ctz(static_cast<unsigned>(beyond));
      beyond &= beyond - 1;
    }
  }
  return count;
}

double squaredRadiusSSE2(const VertexSlots& in)
{
  __m128d m = _mm_setzero_pd();
  for (int t = 0; t < in.Count; t += 2)
  {
    const __m128d a = _mm_loadu_pd(in.X + t), b = _mm_loadu_pd(in.Y + t), c = _mm_loadu_pd(in.Z + t);
    const __m128d d = _mm_add_pd(_mm_add_pd(_mm_mul_pd(a, a), _mm_mul_pd(b, b)), _mm_mul_pd(c, c));
    m = _mm_max_pd(d, m); // NaN in d: m is kept
  }
  double pair[2];
  _mm_storeu_pd(pair, m);
  return std::max(pair[0], pair[1]);
}
#endif

#ifdef CVT_CONVEXCELL_AVX
// For each 4-bit mask, the positions of its set bits (then padding).
struct BitPositionTable
{
  std::array<std::array<int, 4>, 16> Positions{};
  BitPositionTable()
  {
    for (int mask = 0; mask < 16; ++mask)
    {
      int n = 0;
      for (int b = 0; b < 4; ++b)
      {
        if (mask & (1 << b))
        {
          Positions[mask][n++] = b;
        }
      }
    }
  }
  const std::array<int, 4>& operator[](int mask) const { return Positions[mask]; }
};
const BitPositionTable BitPositions;
constexpr int BitCounts[16] = { 0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4 };

// AVX without FMA: a fused multiply-add would round differently from the
// SSE2 path.
__attribute__((target("avx"))) int signPassAVX(const VertexSlots& in, const double plane[3],
  double offset, double snap, double* __restrict side, int* __restrict conflicts)
{
  const __m256d vx = _mm256_set1_pd(plane[0]), vy = _mm256_set1_pd(plane[1]),
                vz = _mm256_set1_pd(plane[2]), vh = _mm256_set1_pd(offset),
                vs = _mm256_set1_pd(snap);
  int count = 0;
  for (int t = 0; t < in.Count; t += 4)
  {
    const __m256d d =
      _mm256_sub_pd(_mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(vx, _mm256_loadu_pd(in.X + t)),
                                    _mm256_mul_pd(vy, _mm256_loadu_pd(in.Y + t))),
                      _mm256_mul_pd(vz, _mm256_loadu_pd(in.Z + t))),
        vh);
    _mm256_storeu_pd(side + t, d);
    const int beyond = _mm256_movemask_pd(_mm256_cmp_pd(d, vs, _CMP_GT_OQ));
    // The set bits' positions, by table: no branch to mispredict.
    const auto& at = BitPositions[beyond];
    conflicts[count] = t + at[0];
    conflicts[count + 1] = t + at[1];
    conflicts[count + 2] = t + at[2];
    conflicts[count + 3] = t + at[3];
    count += BitCounts[beyond];
  }
  return count;
}

__attribute__((target("avx"))) double squaredRadiusAVX(const VertexSlots& in)
{
  __m256d m = _mm256_setzero_pd();
  for (int t = 0; t < in.Count; t += 4)
  {
    const __m256d a = _mm256_loadu_pd(in.X + t), b = _mm256_loadu_pd(in.Y + t),
                  c = _mm256_loadu_pd(in.Z + t);
    const __m256d d =
      _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(a, a), _mm256_mul_pd(b, b)), _mm256_mul_pd(c, c));
    m = _mm256_max_pd(d, m); // NaN in d: m is kept
  }
  double quad[4];
  _mm256_storeu_pd(quad, m);
  return std::max(std::max(quad[0], quad[1]), std::max(quad[2], quad[3]));
}
#endif

} // namespace

// Constant-initialised to the plain kernels, so that a cell clipped by
// another file's static initialiser (before the choice below runs) still
// finds working ones; all give the same bits.
CellKernels ActiveCellKernels = { signPassPortable, squaredRadiusPortable };

void selectCellSimd(CellSimd simd)
{
  CellKernels k = { signPassPortable, squaredRadiusPortable };
  if (simd != CellSimd::Portable)
  {
#ifdef __SSE2__
    k = { signPassSSE2, squaredRadiusSSE2 };
#endif
#ifdef CVT_CONVEXCELL_AVX
    if (simd == CellSimd::Widest && __builtin_cpu_supports("avx"))
    {
      k = { signPassAVX, squaredRadiusAVX };
    }
#endif
  }
  ActiveCellKernels = k;
}

namespace
{
// The widest kernels, chosen when the library is loaded.
const bool WidestSelected = (selectCellSimd(CellSimd::Widest), true);
} // namespace

} // namespace cvt
