#include "Voronoi/ConvexCell.h"

#include <algorithm>
#include <cmath>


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
  if (Capacity < 8)
  {
    reserveSlots(8);
  }
  // The previous cell's slots beyond the box's are free again.
  for (int t = 8; t < Used; ++t)
  {
    Triangles[t].Planes[0] = -1;
    X[t] = Y[t] = Z[t] = NAN;
  }
  Used = Slots = 8;
  for (int c = 0; c < 8; ++c)
  {
    Triangles[c].Planes = box.Planes[c];
    Triangles[c].Neighbors = box.Neighbors[c];
    X[c] = c & 1 ? hi.x() : lo.x();
    Y[c] = c & 2 ? hi.y() : lo.y();
    Z[c] = c & 4 ? hi.z() : lo.z();
  }
  Labels.assign(6, label);
  LabelMixes.assign(6, mixLabel(label));
  Feet.resize(6);
  for (int a = 0; a < 3; ++a)
  {
    Feet[2 * a] = Feet[2 * a + 1] = Eigen::Vector3d::Zero();
    Feet[2 * a][a] = lo[a];
    Feet[2 * a + 1][a] = hi[a];
  }
  FreeTop = 0;
  Alive = 8;
}

Eigen::Vector3d ConvexCell::vertexMean() const
{
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int t = 0; t < Used; ++t)
  {
    if (Triangles[t].Planes[0] >= 0)
    {
      sum += point(t);
    }
  }
  return sum / std::max(Alive, 1);
}

void ConvexCell::reserveSlots(int slots)
{
  slots = (slots + 3) & ~3; // the kernels read whole blocks of four
  // Plus the scratch slot, past every slot the kernels read.
  Triangles.resize(slots + 1);
  Triangles[slots].Planes[0] = -1;
  X.resize(slots + 1, NAN);
  Y.resize(slots + 1, NAN);
  Z.resize(slots + 1, NAN);
  Capacity = slots;
  Side.resize(slots);
  FreeSlots.resize(slots + 1);
  Conflicts.resize(slots + 4); // the sign pass writes four at a time
  Boundary.resize(3 * slots + 1); // three edges per conflict, one written past
}

double ConvexCell::squaredRadius() const
{
  return ActiveCellKernels.SquaredRadius({ X.data(), Y.data(), Z.data(), Slots });
}

ConeMoments ConvexCell::coneMoments() const
{
  // The kernel reads a triangle as six ints, its planes then its neighbours.
  static_assert(sizeof(Triangle) == 6 * sizeof(int), "Triangle is six ints");
  static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "a foot is three doubles");
  return ActiveCellKernels.Moments({ X.data(), Y.data(), Z.data(), Slots },
    { reinterpret_cast<const int*>(Triangles.data()), Feet.data()->data() });
}

std::uint64_t ConvexCell::faceHash() const
{
  // A sum of mixed labels: independent of the order of the triangles. A
  // free slot reads plane 0's and adds nothing (masks: no branch).
  std::uint64_t hash = 0;
  for (int t = 0; t < Used; ++t)
  {
    const auto& planes = Triangles[t].Planes;
    const int alive = -static_cast<int>(planes[0] >= 0);
    const std::uint64_t sum =
      LabelMixes[planes[0] & alive] + LabelMixes[planes[1] & alive] + LabelMixes[planes[2] & alive];
    hash += sum & static_cast<std::uint64_t>(static_cast<std::int64_t>(alive));
  }
  return hash;
}

void ConvexCell::bounds(Eigen::Vector3d& lo, Eigen::Vector3d& hi) const
{
  lo = Eigen::Vector3d::Constant(INFINITY);
  hi = -lo;
  for (int t = 0; t < Used; ++t)
  {
    if (Triangles[t].Planes[0] >= 0)
    {
      lo = lo.cwiseMin(point(t));
      hi = hi.cwiseMax(point(t));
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
  const int conflicts = ActiveCellKernels.SignPass({ X.data(), Y.data(), Z.data(), Slots },
    direction, offset, snap, Side.data(), Conflicts.data());
  if (conflicts == 0)
  {
    return ClipResult::Unchanged;
  }
  if (conflicts == Alive)
  {
    for (int t = 0; t < Used; ++t)
    {
      Triangles[t].Planes[0] = -1;
      X[t] = Y[t] = Z[t] = NAN;
    }
    Alive = 0;
    return ClipResult::Empty;
  }

  const int plane = static_cast<int>(Labels.size());
  Labels.push_back(label);
  LabelMixes.push_back(mixLabel(label));
  Feet.push_back(normal * (offset / normal.squaredNorm()));
  if (StartsAt.size() < Labels.size())
  {
    StartsAt.resize(Labels.size());
    EndsAt.resize(Labels.size());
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
  // First the boundary edges (conflict c, edge k) as 4 c + k, listed
  // without a branch (whether a neighbour is kept is a coin toss to the
  // branch predictor), then the new triangles. A conflict with no boundary
  // edge (inside the zone) is freed at once (nothing reads it again): its
  // slot is marked free, or the scratch slot is, by masks.
  int edges = 0;
  for (int c = 0; c < conflicts; ++c)
  {
    const int t = Conflicts[c];
    const auto& across = Triangles[t].Neighbors;
    const int before = edges;
    Boundary[edges] = 4 * c;
    edges += !(Side[across[0]] > snap);
    Boundary[edges] = 4 * c + 1;
    edges += !(Side[across[1]] > snap);
    Boundary[edges] = 4 * c + 2;
    edges += !(Side[across[2]] > snap);
    const int inside = edges == before;
    const int freed = (t & -inside) | (Capacity & (inside - 1));
    Triangles[freed].Planes[0] = -1;
    X[freed] = Y[freed] = Z[freed] = NAN;
    FreeSlots[FreeTop + 1] = t;
    FreeTop += inside;
  }
  if (edges == 0)
  {
    return ClipResult::Failed; // no boundary: the triangles do not form one sphere
  }
  if (Used + edges > Capacity)
  {
    reserveSlots(2 * (Used + edges));
  }
  // The last new triangle of each conflict takes its slot (nothing reads
  // it after), the others a free slot, else a new one: chosen by masks, not
  // selects (the compiler turns those into branches, and which comes is a
  // coin toss). Boundary[edges] ends the last conflict's run.
  Boundary[edges] = -4;
  int created = 0, last = -1;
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
    const int own = (Boundary[e + 1] >> 2) != c, fromStack = FreeTop > 0;
    const int spare = (FreeSlots[FreeTop] & -fromStack) | (Used & (fromStack - 1)); // FreeSlots[0] is readable
    const int n = (t & -own) | (spare & (own - 1));
    FreeTop -= (1 - own) & fromStack;
    Used += (1 - own) & (1 - fromStack);
    // A vertex snapped onto the plane (0 < side <= snap) counts as on it.
    const double lambda = Side[t] / (Side[t] - std::min(Side[u], 0.0));
    const double x = X[t] + lambda * (X[u] - X[t]);
    const double y = Y[t] + lambda * (Y[u] - Y[t]);
    const double z = Z[t] + lambda * (Z[u] - Z[t]);
    auto& back = Triangles[u].Neighbors;
    back[indexOf(back, t)] = n;
    Triangles[n].Planes = { a, b, plane };
    Triangles[n].Neighbors = { u, -1, -1 };
    X[n] = x;
    Y[n] = y;
    Z[n] = z;
    StartStamp[a] = Round;
    StartsAt[a] = n;
    EndsAt[a] = b;
    last = n;
    ++created;
  }
  Slots = std::max(Slots, (Used + 3) & ~3);
  // Link the fan, walking round it by plane from the last new triangle's
  // start: the edge (a, b) is followed by the one starting at b, and
  // (a, b, plane) meets that one's triangle across (b, plane). Each edge
  // must have a follower, and the walk must come back to its start after
  // all of them, not before: then no plane was passed twice, the boundary
  // is one cycle, the zone a disk. (By plane, one load a step: by
  // triangle, the walk was a chain of three.)
  const int start = Triangles[last].Planes[0];
  int p = start, steps = 0;
  do
  {
    const int q = EndsAt[p];
    if (StartStamp[q] != Round)
    {
      return ClipResult::Failed;
    }
    const int n = StartsAt[p], m = StartsAt[q];
    Triangles[n].Neighbors[1] = m;
    Triangles[m].Neighbors[2] = n;
    p = q;
  } while (++steps < created && p != start);
  if (p != start || steps != created)
  {
    return ClipResult::Failed;
  }
  Alive += created - conflicts;
  return ClipResult::Clipped;
}

} // namespace cvt
