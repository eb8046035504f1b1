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

// The lanes of four added as (0 + 1) + (2 + 3), in every kernel.
double laneSum(const double (&l)[4])
{
  return (l[0] + l[1]) + (l[2] + l[3]);
}

ConeMoments coneMomentsFromLanes(const double (&volume)[4], const double (&fx)[4],
  const double (&fy)[4], const double (&fz)[4], const double (&second)[4])
{
  ConeMoments m;
  m.Volume6 = laneSum(volume);
  m.First24[0] = laneSum(fx);
  m.First24[1] = laneSum(fy);
  m.First24[2] = laneSum(fz);
  m.Second120 = laneSum(second);
  return m;
}

// Each lane of four accumulates the slots t = lane (mod 4). A free slot's
// a, b and f are zero (its indices are replaced by 0 and its vertex by
// the origin), so it adds 0.
ConeMoments coneMomentsPortable(const VertexSlots& in, const TriangleSlots& cells)
{
  double volume[4] = {}, fx[4] = {}, fy[4] = {}, fz[4] = {}, second[4] = {};
  for (int t = 0; t < in.Count; ++t)
  {
    const int lane = t & 3;
    const int* triangle = cells.Triangles + 6 * t;
    const bool alive = triangle[0] >= 0;
    const double ax = alive ? in.X[t] : 0.0, ay = alive ? in.Y[t] : 0.0, az = alive ? in.Z[t] : 0.0;
    for (int k = 0; k < 3; ++k)
    {
      const int u = alive ? triangle[3 + k] : 0;
      const double* f = cells.Feet + 3 * (alive ? triangle[k == 2 ? 0 : k + 1] : 0);
      const double bx = alive ? in.X[u] : 0.0, by = alive ? in.Y[u] : 0.0, bz = alive ? in.Z[u] : 0.0;
      const double gx = alive ? f[0] : 0.0, gy = alive ? f[1] : 0.0, gz = alive ? f[2] : 0.0;
      const double cx = ay * bz - az * by, cy = az * bx - ax * bz, cz = ax * by - ay * bx;
      const double v = (gx * cx + gy * cy) + gz * cz;
      const double sx = (gx + ax) + bx, sy = (gy + ay) + by, sz = (gz + az) + bz;
      const double q = (((gx * gx + gy * gy) + gz * gz) + ((ax * ax + ay * ay) + az * az)) +
        (((bx * bx + by * by) + bz * bz) + ((sx * sx + sy * sy) + sz * sz));
      volume[lane] += v;
      fx[lane] += v * sx;
      fy[lane] += v * sy;
      fz[lane] += v * sz;
      second[lane] += v * q;
    }
  }
  return coneMomentsFromLanes(volume, fx, fy, fz, second);
}

int planesBeyondPortable(const VertexSlots& in, const double planes[4][5], double& squaredRadius)
{
  squaredRadius = squaredRadiusPortable(in);
  int beyond = 0;
  for (int p = 0; p < 4; ++p)
  {
    bool any = false;
    for (int t = 0; t < in.Count; ++t)
    {
      any |= planes[p][0] * in.X[t] + planes[p][1] * in.Y[t] + planes[p][2] * in.Z[t] - planes[p][3] >
        planes[p][4];
    }
    beyond |= static_cast<int>(any) << p;
  }
  return beyond;
}

// d2 = (dx^2 + dy^2) + dz^2 in every kernel.
int nearSitesPortable(const SitePoints& p, const SlotRange* ranges, int rangeCount, const double x[3],
  double limit2, int self, double* __restrict d2s, int* __restrict slots, int count)
{
  for (int r = 0; r < rangeCount; ++r)
  {
    for (int k = ranges[r].Begin; k < ranges[r].End; ++k)
    {
      const double dx = p.X[k] - x[0], dy = p.Y[k] - x[1], dz = p.Z[k] - x[2];
      const double d2 = (dx * dx + dy * dy) + dz * dz;
      d2s[count] = d2;
      slots[count] = k;
      count += (d2 < limit2) & (k != self);
    }
  }
  return count;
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

__attribute__((target("avx"))) inline __m256d squaredNormAVX(__m256d x, __m256d y, __m256d z)
{
  return _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(x, x), _mm256_mul_pd(y, y)), _mm256_mul_pd(z, z));
}

// The largest of the four lanes (NaN-free: the maxima below keep NaN out).
__attribute__((target("avx"))) inline double laneMaxAVX(__m256d x)
{
  double quad[4];
  _mm256_storeu_pd(quad, x);
  return std::max(std::max(quad[0], quad[1]), std::max(quad[2], quad[3]));
}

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
    const __m256d d =
      squaredNormAVX(_mm256_loadu_pd(in.X + t), _mm256_loadu_pd(in.Y + t), _mm256_loadu_pd(in.Z + t));
    m = _mm256_max_pd(d, m); // NaN in d: m is kept
  }
  return laneMaxAVX(m);
}

__attribute__((target("avx"))) int planesBeyondAVX(const VertexSlots& in, const double planes[4][5],
  double& squaredRadius)
{
  __m256d radius = _mm256_setzero_pd();
  __m256d any[4];
  for (int p = 0; p < 4; ++p)
  {
    any[p] = _mm256_setzero_pd();
  }
  for (int t = 0; t < in.Count; t += 4)
  {
    const __m256d x = _mm256_loadu_pd(in.X + t), y = _mm256_loadu_pd(in.Y + t),
                  z = _mm256_loadu_pd(in.Z + t);
    radius = _mm256_max_pd(squaredNormAVX(x, y, z), radius); // NaN: radius is kept
    for (int p = 0; p < 4; ++p)
    {
      const __m256d d = _mm256_sub_pd(
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(planes[p][0]), x),
                        _mm256_mul_pd(_mm256_set1_pd(planes[p][1]), y)),
          _mm256_mul_pd(_mm256_set1_pd(planes[p][2]), z)),
        _mm256_set1_pd(planes[p][3]));
      any[p] = _mm256_or_pd(any[p], _mm256_cmp_pd(d, _mm256_set1_pd(planes[p][4]), _CMP_GT_OQ));
    }
  }
  squaredRadius = laneMaxAVX(radius);
  int beyond = 0;
  for (int p = 0; p < 4; ++p)
  {
    beyond |= static_cast<int>(_mm256_movemask_pd(any[p]) != 0) << p;
  }
  return beyond;
}

// The lanes of a block of four that lie before the end of a range.
constexpr int LanesBefore[5] = { 0, 1, 3, 7, 15 };

__attribute__((target("avx"))) int nearSitesAVX(const SitePoints& p, const SlotRange* ranges,
  int rangeCount, const double x[3], double limit2, int self, double* __restrict d2s,
  int* __restrict slots, int count)
{
  const __m256d vx = _mm256_set1_pd(x[0]), vy = _mm256_set1_pd(x[1]), vz = _mm256_set1_pd(x[2]),
                vl = _mm256_set1_pd(limit2);
  for (int r = 0; r < rangeCount; ++r)
  {
    const int end = ranges[r].End;
    for (int k = ranges[r].Begin; k < end; k += 4)
    {
      const __m256d dx = _mm256_sub_pd(_mm256_loadu_pd(p.X + k), vx);
      const __m256d dy = _mm256_sub_pd(_mm256_loadu_pd(p.Y + k), vy);
      const __m256d dz = _mm256_sub_pd(_mm256_loadu_pd(p.Z + k), vz);
      const __m256d d2 = squaredNormAVX(dx, dy, dz);
      const unsigned selfLane = static_cast<unsigned>(self - k);
      const int keep = _mm256_movemask_pd(_mm256_cmp_pd(d2, vl, _CMP_LT_OQ)) &
        LanesBefore[std::min(end - k, 4)] & ~(static_cast<int>(selfLane < 4u) << (selfLane & 3u));
      double lane[4];
      _mm256_storeu_pd(lane, d2);
      // The kept lanes' positions, by table: no branch to mispredict.
      const auto& at = BitPositions[keep];
      for (int j = 0; j < 4; ++j)
      {
        d2s[count + j] = lane[at[j]];
        slots[count + j] = k + at[j];
      }
      count += BitCounts[keep];
    }
  }
  return count;
}

// With AVX-512 (F and VL): eight lanes, masked loads for the row's tail,
// and the kept lanes packed by compress (in registers: compress to memory
// is slow on some processors), so up to eight entries are written.
// AVX-512F has fused multiply-adds, which the compiler would contract the
// products and sums into: they round differently, so not here.
constexpr unsigned LanesBefore8[9] = { 0x00, 0x01, 0x03, 0x07, 0x0f, 0x1f, 0x3f, 0x7f, 0xff };

__attribute__((target("avx512f,avx512vl"), optimize("fp-contract=off"))) int nearSitesAVX512(
  const SitePoints& p, const SlotRange* ranges, int rangeCount, const double x[3], double limit2,
  int self, double* __restrict d2s, int* __restrict slots, int count)
{
  const __m512d vx = _mm512_set1_pd(x[0]), vy = _mm512_set1_pd(x[1]), vz = _mm512_set1_pd(x[2]),
                vl = _mm512_set1_pd(limit2);
  const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  for (int r = 0; r < rangeCount; ++r)
  {
    const int end = ranges[r].End;
    for (int k = ranges[r].Begin; k < end; k += 8)
    {
      const __mmask8 valid = static_cast<__mmask8>(LanesBefore8[std::min(end - k, 8)]);
      const __m512d dx = _mm512_sub_pd(_mm512_maskz_loadu_pd(valid, p.X + k), vx);
      const __m512d dy = _mm512_sub_pd(_mm512_maskz_loadu_pd(valid, p.Y + k), vy);
      const __m512d dz = _mm512_sub_pd(_mm512_maskz_loadu_pd(valid, p.Z + k), vz);
      const __m512d d2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)),
        _mm512_mul_pd(dz, dz));
      const unsigned selfLane = static_cast<unsigned>(self - k);
      const unsigned notSelf = ~(static_cast<unsigned>(selfLane < 8u) << (selfLane & 7u));
      const __mmask8 keep =
        static_cast<__mmask8>(_mm512_mask_cmp_pd_mask(valid, d2, vl, _CMP_LT_OQ) & notSelf);
      _mm512_storeu_pd(d2s + count, _mm512_maskz_compress_pd(keep, d2));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(slots + count),
        _mm256_maskz_compress_epi32(keep, _mm256_add_epi32(_mm256_set1_epi32(k), lanes)));
      count += __builtin_popcount(keep);
    }
  }
  return count;
}

// The portable kernel's operations, four slots at a time; a, b and f are
// gathered by slot and plane, and zeroed for free slots by a mask.
__attribute__((target("avx"))) ConeMoments coneMomentsAVX(const VertexSlots& in,
  const TriangleSlots& cells)
{
  const __m256d zero = _mm256_setzero_pd();
  __m256d volume = zero, fx = zero, fy = zero, fz = zero, second = zero;
  for (int t = 0; t < in.Count; t += 4)
  {
    const int* triangles = cells.Triangles + 6 * t;
    int alive[4];
    for (int l = 0; l < 4; ++l)
    {
      alive[l] = triangles[6 * l] >= 0;
    }
    const __m256d live = _mm256_castsi256_pd(_mm256_set_epi64x(-static_cast<long long>(alive[3]),
      -static_cast<long long>(alive[2]), -static_cast<long long>(alive[1]),
      -static_cast<long long>(alive[0])));
    const __m256d ax = _mm256_and_pd(live, _mm256_loadu_pd(in.X + t));
    const __m256d ay = _mm256_and_pd(live, _mm256_loadu_pd(in.Y + t));
    const __m256d az = _mm256_and_pd(live, _mm256_loadu_pd(in.Z + t));
    for (int k = 0; k < 3; ++k)
    {
      int u[4];
      const double* f[4];
      for (int l = 0; l < 4; ++l)
      {
        // Masked, not selected: whether a slot is free must not be a branch.
        u[l] = triangles[6 * l + 3 + k] & -alive[l];
        f[l] = cells.Feet + 3 * (triangles[6 * l + (k == 2 ? 0 : k + 1)] & -alive[l]);
      }
      const __m256d bx = _mm256_and_pd(live, _mm256_set_pd(in.X[u[3]], in.X[u[2]], in.X[u[1]], in.X[u[0]]));
      const __m256d by = _mm256_and_pd(live, _mm256_set_pd(in.Y[u[3]], in.Y[u[2]], in.Y[u[1]], in.Y[u[0]]));
      const __m256d bz = _mm256_and_pd(live, _mm256_set_pd(in.Z[u[3]], in.Z[u[2]], in.Z[u[1]], in.Z[u[0]]));
      const __m256d gx = _mm256_and_pd(live, _mm256_set_pd(f[3][0], f[2][0], f[1][0], f[0][0]));
      const __m256d gy = _mm256_and_pd(live, _mm256_set_pd(f[3][1], f[2][1], f[1][1], f[0][1]));
      const __m256d gz = _mm256_and_pd(live, _mm256_set_pd(f[3][2], f[2][2], f[1][2], f[0][2]));
      const __m256d cx = _mm256_sub_pd(_mm256_mul_pd(ay, bz), _mm256_mul_pd(az, by));
      const __m256d cy = _mm256_sub_pd(_mm256_mul_pd(az, bx), _mm256_mul_pd(ax, bz));
      const __m256d cz = _mm256_sub_pd(_mm256_mul_pd(ax, by), _mm256_mul_pd(ay, bx));
      const __m256d v = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(gx, cx), _mm256_mul_pd(gy, cy)),
        _mm256_mul_pd(gz, cz));
      const __m256d sx = _mm256_add_pd(_mm256_add_pd(gx, ax), bx);
      const __m256d sy = _mm256_add_pd(_mm256_add_pd(gy, ay), by);
      const __m256d sz = _mm256_add_pd(_mm256_add_pd(gz, az), bz);
      const __m256d q = _mm256_add_pd(_mm256_add_pd(squaredNormAVX(gx, gy, gz), squaredNormAVX(ax, ay, az)),
        _mm256_add_pd(squaredNormAVX(bx, by, bz), squaredNormAVX(sx, sy, sz)));
      volume = _mm256_add_pd(volume, v);
      fx = _mm256_add_pd(fx, _mm256_mul_pd(v, sx));
      fy = _mm256_add_pd(fy, _mm256_mul_pd(v, sy));
      fz = _mm256_add_pd(fz, _mm256_mul_pd(v, sz));
      second = _mm256_add_pd(second, _mm256_mul_pd(v, q));
    }
  }
  double lanes[5][4];
  _mm256_storeu_pd(lanes[0], volume);
  _mm256_storeu_pd(lanes[1], fx);
  _mm256_storeu_pd(lanes[2], fy);
  _mm256_storeu_pd(lanes[3], fz);
  _mm256_storeu_pd(lanes[4], second);
  return coneMomentsFromLanes(lanes[0], lanes[1], lanes[2], lanes[3], lanes[4]);
}
#endif

} // namespace

// Constant-initialised to the plain kernels, so that a cell clipped by
// another file's static initialiser (before the choice below runs) still
// finds working ones; all give the same bits.
namespace
{
constexpr CellKernels PortableKernels = { signPassPortable, squaredRadiusPortable, planesBeyondPortable,
  coneMomentsPortable, nearSitesPortable };
} // namespace

CellKernels ActiveCellKernels = PortableKernels;

void selectCellSimd(CellSimd simd)
{
  CellKernels k = PortableKernels;
  if (simd != CellSimd::Portable)
  {
#ifdef __SSE2__
    k.SignPass = signPassSSE2;
    k.SquaredRadius = squaredRadiusSSE2;
#endif
#ifdef CVT_CONVEXCELL_AVX
    if (simd == CellSimd::Widest && __builtin_cpu_supports("avx"))
    {
      k = { signPassAVX, squaredRadiusAVX, planesBeyondAVX, coneMomentsAVX, nearSitesAVX };
      if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl"))
      {
        k.NearSites = nearSitesAVX512;
      }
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
