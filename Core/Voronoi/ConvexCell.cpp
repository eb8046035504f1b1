#include "Voronoi/ConvexCell.h"

#include <algorithm>
#include <cmath>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

namespace cvt
{
namespace
{

constexpr int NextCorner[3] = { 1, 2, 0 };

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

void ConvexCell::setBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int label)
{
  static const BoxTriangles box;
  Triangles.resize(8);
  X.resize(8);
  Y.resize(8);
  Z.resize(8);
  for (int c = 0; c < 8; ++c)
  {
    Triangles[c].Planes = box.Planes[c];
    Triangles[c].Neighbors = box.Neighbors[c];
    X[c] = c & 1 ? hi.x() : lo.x();
    Y[c] = c & 2 ? hi.y() : lo.y();
    Z[c] = c & 4 ? hi.z() : lo.z();
  }
  Labels.assign(6, label);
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
  X.push_back(NAN);
  Y.push_back(NAN);
  Z.push_back(NAN);
  return static_cast<int>(Triangles.size()) - 1;
}

double ConvexCell::squaredRadius() const
{
  const int slots = static_cast<int>(X.size());
  const double* x = X.data();
  const double* y = Y.data();
  const double* z = Z.data();
  double r = 0.0;
  int t = 0;
#ifdef __SSE2__
  __m128d m = _mm_setzero_pd();
  for (; t + 2 <= slots; t += 2)
  {
    const __m128d a = _mm_loadu_pd(x + t), b = _mm_loadu_pd(y + t), c = _mm_loadu_pd(z + t);
    const __m128d d = _mm_add_pd(_mm_add_pd(_mm_mul_pd(a, a), _mm_mul_pd(b, b)), _mm_mul_pd(c, c));
    m = _mm_max_pd(d, m); // NaN (free slots) in d: m is kept
  }
  double pair[2];
  _mm_storeu_pd(pair, m);
  r = std::max(pair[0], pair[1]);
#endif
  for (; t < slots; ++t)
  {
    const double d = x[t] * x[t] + y[t] * y[t] + z[t] * z[t];
    r = d > r ? d : r; // NaN (free slots) never wins
  }
  return r;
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
  const int slots = static_cast<int>(Triangles.size());
  Side.resize(slots);
  Conflicts.clear();
  {
    // The sign pass (vectorised), collecting the conflicts: most tests end
    // here with none.
    const double nx = normal.x(), ny = normal.y(), nz = normal.z();
    const double* __restrict x = X.data();
    const double* __restrict y = Y.data();
    const double* __restrict z = Z.data();
    double* __restrict side = Side.data();
    int t = 0;
#ifdef __SSE2__
    const __m128d vx = _mm_set1_pd(nx), vy = _mm_set1_pd(ny), vz = _mm_set1_pd(nz),
                  vh = _mm_set1_pd(offset), vs = _mm_set1_pd(snap);
    for (; t + 2 <= slots; t += 2)
    {
      const __m128d d = _mm_sub_pd(_mm_add_pd(_mm_add_pd(_mm_mul_pd(vx, _mm_loadu_pd(x + t)),
                                                _mm_mul_pd(vy, _mm_loadu_pd(y + t))),
                                     _mm_mul_pd(vz, _mm_loadu_pd(z + t))),
        vh);
      _mm_storeu_pd(side + t, d);
      const int beyond = _mm_movemask_pd(_mm_cmpgt_pd(d, vs)); // NaN (free slots): no
      if (beyond != 0)
      {
        if (beyond & 1)
        {
          Conflicts.push_back(t);
        }
        if (beyond & 2)
        {
          Conflicts.push_back(t + 1);
        }
      }
    }
#endif
    for (; t < slots; ++t)
    {
      side[t] = nx * x[t] + ny * y[t] + nz * z[t] - offset;
      if (side[t] > snap)
      {
        Conflicts.push_back(t);
      }
    }
    if (Conflicts.empty())
    {
      return ClipResult::Unchanged;
    }
  }
  if (static_cast<int>(Conflicts.size()) == Alive)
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
  Created.clear();
  std::size_t reused = 0;
  for (std::size_t c = 0; c < Conflicts.size(); ++c)
  {
    const int t = Conflicts[c];
    for (int k = 0; k < 3; ++k)
    {
      const int u = Triangles[t].Neighbors[k];
      if (Side[u] > snap)
      {
        continue;
      }
      const int a = Triangles[t].Planes[k], b = Triangles[t].Planes[NextCorner[k]];
      if (StartStamp[a] == Round)
      {
        return ClipResult::Failed; // the zone's boundary passes a plane twice: not a disk
      }
      const int created = reused < c ? Conflicts[reused++] : newSlot();
      Triangles[created].Planes = { a, b, plane };
      Triangles[created].Neighbors = { u, -1, -1 };
      auto& back = Triangles[u].Neighbors;
      (back[0] == t ? back[0] : back[1] == t ? back[1] : back[2]) = created;
      // A vertex snapped onto the plane (0 < side <= snap) counts as on it.
      const double lambda = Side[t] / (Side[t] - std::min(Side[u], 0.0));
      X[created] = X[t] + lambda * (X[u] - X[t]);
      Y[created] = Y[t] + lambda * (Y[u] - Y[t]);
      Z[created] = Z[t] + lambda * (Z[u] - Z[t]);
      StartStamp[a] = Round;
      StartsAt[a] = created;
      Created.push_back(created);
    }
  }
  if (Created.empty())
  {
    return ClipResult::Failed; // no boundary: the triangles do not form one sphere
  }
  // Link the fan: (a, b, plane) meets the new triangle starting at b across
  // (b, plane). Ends must be distinct too, and the fan one cycle.
  for (int created : Created)
  {
    const int b = Triangles[created].Planes[1];
    if (StartStamp[b] != Round)
    {
      return ClipResult::Failed;
    }
    const int next = StartsAt[b];
    if (Triangles[next].Neighbors[2] >= 0)
    {
      return ClipResult::Failed;
    }
    Triangles[created].Neighbors[1] = next;
    Triangles[next].Neighbors[2] = created;
  }
  std::size_t cycle = 1;
  for (int u = Triangles[Created[0]].Neighbors[1]; u != Created[0]; u = Triangles[u].Neighbors[1])
  {
    ++cycle;
  }
  if (cycle != Created.size())
  {
    return ClipResult::Failed;
  }
  for (std::size_t c = reused; c < Conflicts.size(); ++c)
  {
    const int t = Conflicts[c];
    Triangles[t].Planes[0] = -1;
    X[t] = Y[t] = Z[t] = NAN;
    FreeSlots.push_back(t);
  }
  Alive += static_cast<int>(Created.size()) - static_cast<int>(Conflicts.size());
  return ClipResult::Clipped;
}

} // namespace cvt
