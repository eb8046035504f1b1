#include "Voronoi/ConvexCell.h"

#include <algorithm>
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

constexpr int NextCorner[3] = { 1, 2, 0 };

// The sign pass of clip() and the radius, over slots in blocks of four
// (free slots and the padding hold NaN, which no comparison counts):
// side[t] = n . x_t - h, the slots beyond `snap` listed in `conflicts`,
// their number returned. With AVX where the processor has it (chosen at
// run time: the library is built for plain x86-64); the same operations
// in the same order either way, so the results are bit-identical.
struct SignPassInput
{
  const double *X, *Y, *Z;
  int Slots; // a multiple of 4
};

int signPassPortable(const SignPassInput& in, const double plane[3], double offset, double snap,
  double* __restrict side, int* __restrict conflicts)
{
  int count = 0;
  for (int t = 0; t < in.Slots; ++t)
  {
    side[t] = plane[0] * in.X[t] + plane[1] * in.Y[t] + plane[2] * in.Z[t] - offset;
    conflicts[count] = t;
    count += side[t] > snap;
  }
  return count;
}

double squaredRadiusPortable(const SignPassInput& in)
{
  double r = 0.0;
  for (int t = 0; t < in.Slots; ++t)
  {
    const double d = in.X[t] * in.X[t] + in.Y[t] * in.Y[t] + in.Z[t] * in.Z[t];
    r = d > r ? d : r; // NaN never wins
  }
  return r;
}

#ifdef __SSE2__
int signPassSSE2(const SignPassInput& in, const double plane[3], double offset, double snap,
  double* __restrict side, int* __restrict conflicts)
{
  const __m128d vx = _mm_set1_pd(plane[0]), vy = _mm_set1_pd(plane[1]), vz = _mm_set1_pd(plane[2]),
                vh = _mm_set1_pd(offset), vs = _mm_set1_pd(snap);
  int count = 0;
  for (int t = 0; t < in.Slots; t += 2)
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

double squaredRadiusSSE2(const SignPassInput& in)
{
  __m128d m = _mm_setzero_pd();
  for (int t = 0; t < in.Slots; t += 2)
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
__attribute__((target("avx"))) int signPassAVX(const SignPassInput& in, const double plane[3],
  double offset, double snap, double* __restrict side, int* __restrict conflicts)
{
  const __m256d vx = _mm256_set1_pd(plane[0]), vy = _mm256_set1_pd(plane[1]),
                vz = _mm256_set1_pd(plane[2]), vh = _mm256_set1_pd(offset),
                vs = _mm256_set1_pd(snap);
  int count = 0;
  for (int t = 0; t < in.Slots; t += 4)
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

__attribute__((target("avx"))) double squaredRadiusAVX(const SignPassInput& in)
{
  __m256d m = _mm256_setzero_pd();
  for (int t = 0; t < in.Slots; t += 4)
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

struct SignPassKernels
{
  int (*SignPass)(const SignPassInput&, const double*, double, double, double*, int*) =
    signPassPortable;
  double (*SquaredRadius)(const SignPassInput&) = squaredRadiusPortable;

  explicit SignPassKernels(ConvexCell::Simd simd)
  {
    if (simd == ConvexCell::Simd::Portable)
    {
      return;
    }
#ifdef __SSE2__
    SignPass = signPassSSE2;
    SquaredRadius = squaredRadiusSSE2;
#endif
#ifdef CVT_CONVEXCELL_AVX
    if (simd == ConvexCell::Simd::Widest && __builtin_cpu_supports("avx"))
    {
      SignPass = signPassAVX;
      SquaredRadius = squaredRadiusAVX;
    }
#endif
  }
};

SignPassKernels Kernels(ConvexCell::Simd::Widest);

// The dual of a box: its 8 corners as triangles of the planes 2a + s
// (axis a, s = 1 for the upper side), counter-clockwise seen from outside
// (det of the three outward normals positive), with their neighbours.
struct BoxTriangles
{
  std::array<std::array<int, 3>, 8> Planes;
  std::array<std::array<int, 3>, 8> Neighbors;

  BoxTriangles()
  {
    for (int c = 0; c < 8; ++c)
    {
      const int sx = c & 1, sy = (c >> 1) & 1, sz = (c >> 2) & 1;
      Planes[c] = { sx, 2 + sy, 4 + sz };
      if ((sx + sy + sz) % 2 == 0) // an odd number of lower sides: det < 0
      {
        std::swap(Planes[c][1], Planes[c][2]);
      }
    }
    for (int t = 0; t < 8; ++t)
    {
      for (int k = 0; k < 3; ++k)
      {
        const int a = Planes[t][k], b = Planes[t][(k + 1) % 3];
        for (int u = 0; u < 8; ++u)
        {
          for (int l = 0; l < 3; ++l)
          {
            if (Planes[u][l] == b && Planes[u][(l + 1) % 3] == a)
            {
              Neighbors[t][k] = u;
            }
          }
        }
      }
    }
  }
};

} // namespace

void ConvexCell::selectSimd(Simd simd)
{
  Kernels = SignPassKernels(simd);
}

void ConvexCell::setBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int label)
{
  static const BoxTriangles box;
  Triangles.resize(8);
  if (X.size() < 8)
  {
    reserveSlots(8);
  }
  // The previous cell's slots beyond the box's are free again: NaN.
  for (int t = 8; t < Slots; ++t)
  {
    X[t] = Y[t] = Z[t] = NAN;
  }
  Slots = 8;
  for (int c = 0; c < 8; ++c)
  {
    Triangles[c].Planes = box.Planes[c];
    Triangles[c].Neighbors = box.Neighbors[c];
    X[c] = c & 1 ? hi.x() : lo.x();
    Y[c] = c & 2 ? hi.y() : lo.y();
    Z[c] = c & 4 ? hi.z() : lo.z();
  }
  Labels.assign(6, label);
  Feet.resize(6);
  for (int a = 0; a < 3; ++a)
  {
    Feet[2 * a] = Feet[2 * a + 1] = Eigen::Vector3d::Zero();
    Feet[2 * a][a] = lo[a];
    Feet[2 * a + 1][a] = hi[a];
  }
  FreeSlots.clear();
  Alive = 8;
}

Eigen::Vector3d ConvexCell::vertexMean() const
{
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t t = 0; t < Triangles.size(); ++t)
  {
    if (Triangles[t].Planes[0] >= 0)
    {
      sum += point(static_cast<int>(t));
    }
  }
  return sum / std::max(Alive, 1);
}

int ConvexCell::newSlot()
{
  if (!FreeSlots.empty())
  {
    const int t = FreeSlots.back();
    FreeSlots.pop_back();
    return t;
  }
  Triangles.emplace_back();
  if (static_cast<int>(Triangles.size()) > Slots)
  {
    Slots += 4; // a block of the sign pass's width, NaN until used
    if (Slots > static_cast<int>(X.size()))
    {
      reserveSlots(2 * Slots);
    }
  }
  return static_cast<int>(Triangles.size()) - 1;
}

void ConvexCell::reserveSlots(int slots)
{
  X.resize(slots, NAN);
  Y.resize(slots, NAN);
  Z.resize(slots, NAN);
  Side.resize(slots);
  Conflicts.resize(slots + 4); // the sign pass writes four at a time
}

double ConvexCell::squaredRadius() const
{
  return Kernels.SquaredRadius({ X.data(), Y.data(), Z.data(), Slots });
}

void ConvexCell::bounds(Eigen::Vector3d& lo, Eigen::Vector3d& hi) const
{
  lo = Eigen::Vector3d::Constant(INFINITY);
  hi = -lo;
  for (std::size_t t = 0; t < Triangles.size(); ++t)
  {
    if (Triangles[t].Planes[0] >= 0)
    {
      lo = lo.cwiseMin(point(static_cast<int>(t)));
      hi = hi.cwiseMax(point(static_cast<int>(t)));
    }
  }
}

ConvexCell::ClipResult ConvexCell::clip(const Eigen::Vector3d& normal, double offset, int label,
  double snap)
{
  if (Alive == 0)
  {
    return ClipResult::Empty;
  }
  // Most tests end here, with no conflict.
  const double direction[3] = { normal.x(), normal.y(), normal.z() };
  const int conflicts = Kernels.SignPass({ X.data(), Y.data(), Z.data(), Slots },
    direction, offset, snap, Side.data(), Conflicts.data());
  if (conflicts == 0)
  {
    return ClipResult::Unchanged;
  }
  if (conflicts == Alive)
  {
    for (std::size_t t = 0; t < Triangles.size(); ++t)
    {
      Triangles[t].Planes[0] = -1;
      X[t] = Y[t] = Z[t] = NAN;
    }
    Alive = 0;
    return ClipResult::Empty;
  }

  const int plane = static_cast<int>(Labels.size());
  Labels.push_back(label);
  Feet.push_back(normal * (offset / normal.squaredNorm()));
  if (StartsAt.size() < Labels.size())
  {
    StartsAt.resize(Labels.size());
    StartStamp.resize(Labels.size(), 0);
  }
  if (++Round == 0) // wrapped: no stamp may look current
  {
    std::fill(StartStamp.begin(), StartStamp.end(), 0u);
    Round = 1;
  }

  // One new triangle (a, b, plane) per boundary edge (a, b) of the conflict
  // zone, in place of the conflict triangle t = (a, b, x) next to the kept
  // triangle u = (b, a, y): its vertex is where the plane cuts the old edge
  // from t's vertex to u's.
  // The new triangles take the slots of conflict triangles already dealt
  // with (their Side stays > snap, so those still to come see them as the
  // conflict zone they were), keeping the slots few: every sign pass runs
  // over all of them.
  // First the boundary edges (conflict c, edge k) as 4 c + k, listed
  // without a branch (whether a neighbour is kept is a coin toss to the
  // branch predictor), then the new triangles.
  Boundary.resize(3 * conflicts + 1);
  int edges = 0;
  for (int c = 0; c < conflicts; ++c)
  {
    const auto& across = Triangles[Conflicts[c]].Neighbors;
    Boundary[edges] = 4 * c;
    edges += !(Side[across[0]] > snap);
    Boundary[edges] = 4 * c + 1;
    edges += !(Side[across[1]] > snap);
    Boundary[edges] = 4 * c + 2;
    edges += !(Side[across[2]] > snap);
  }
  int reused = 0, first = -1, created = 0;
  for (int e = 0; e < edges; ++e)
  {
    const int c = Boundary[e] >> 2, k = Boundary[e] & 3;
    const int t = Conflicts[c];
    const int u = Triangles[t].Neighbors[k];
    const int a = Triangles[t].Planes[k], b = Triangles[t].Planes[NextCorner[k]];
    if (StartStamp[a] == Round)
    {
      return ClipResult::Failed; // the zone's boundary passes a plane twice: not a disk
    }
    const int n = reused < c ? Conflicts[reused++] : newSlot();
    Triangles[n].Planes = { a, b, plane };
    Triangles[n].Neighbors = { u, -1, -1 };
    auto& back = Triangles[u].Neighbors;
    back[indexOf(back, t)] = n;
    // A vertex snapped onto the plane (0 < side <= snap) counts as on it.
    const double lambda = Side[t] / (Side[t] - std::min(Side[u], 0.0));
    X[n] = X[t] + lambda * (X[u] - X[t]);
    Y[n] = Y[t] + lambda * (Y[u] - Y[t]);
    Z[n] = Z[t] + lambda * (Z[u] - Z[t]);
    StartStamp[a] = Round;
    StartsAt[a] = n;
    first = created++ == 0 ? n : first;
  }
  if (created == 0)
  {
    return ClipResult::Failed; // no boundary: the triangles do not form one sphere
  }
  // Link the fan, walking it from the first new triangle: (a, b, plane)
  // meets the new triangle starting at b across (b, plane). Each must have
  // one, none may be reached twice, and the walk must close after all of
  // them: one cycle, the zone a disk.
  int u = first, steps = 0;
  do
  {
    const int b = Triangles[u].Planes[1];
    if (StartStamp[b] != Round)
    {
      return ClipResult::Failed;
    }
    const int next = StartsAt[b];
    if (Triangles[next].Neighbors[2] >= 0)
    {
      return ClipResult::Failed;
    }
    Triangles[u].Neighbors[1] = next;
    Triangles[next].Neighbors[2] = u;
    u = next;
  } while (++steps < created && u != first);
  if (u != first || steps != created)
  {
    return ClipResult::Failed;
  }
  for (int c = reused; c < conflicts; ++c)
  {
    const int t = Conflicts[c];
    Triangles[t].Planes[0] = -1;
    X[t] = Y[t] = Z[t] = NAN;
    FreeSlots.push_back(t);
  }
  Alive += created - conflicts;
  return ClipResult::Clipped;
}

} // namespace cvt
