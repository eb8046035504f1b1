// Disjoint sets of the integers 0 .. n-1 (union-find): which corners form
// one fan around a vertex, which triangles one convex part, which pieces of
// a restricted Voronoi cell one connected component, once every touching
// pair has been united.
//
// Union by size with path halving: find and unite take nearly constant
// amortised time whatever the order of the unions. Which member is the root
// is up to the sizes: a root tells sets apart, it does not number them. A
// caller whose output numbers or orders sets takes each set at its first
// member met in a pass over 0 .. n-1 instead.
//
// Hand-written: no Debian library offers a light one, and boost's
// disjoint_sets would pull Boost.Graph's property maps into every
// translation unit that needs these few lines.
#ifndef CVT_COMMON_DISJOINTSETS_H
#define CVT_COMMON_DISJOINTSETS_H

#include <cstddef>
#include <numeric>
#include <utility>
#include <vector>

namespace cvt
{

class DisjointSets
{
public:
  /// The n singletons {0}, ..., {n - 1}.
  explicit DisjointSets(std::size_t n) : Parent(n), Size(n, 1)
  {
    std::iota(Parent.begin(), Parent.end(), 0);
  }

  /// The root of x's set: the same for all its members until the next unite.
  int find(int x)
  {
    while (Parent[x] != x)
    {
      Parent[x] = Parent[Parent[x]]; // path halving
      x = Parent[x];
    }
    return x;
  }

  /// Merges the sets of a and b under the root of the larger (of a's on a
  /// tie); false when they were one set already.
  bool unite(int a, int b)
  {
    a = find(a);
    b = find(b);
    if (a == b)
    {
      return false;
    }
    if (Size[a] < Size[b])
    {
      std::swap(a, b);
    }
    Parent[b] = a;
    Size[a] += Size[b];
    return true;
  }

private:
  std::vector<int> Parent;
  std::vector<int> Size; // of the set, at its root
};

} // namespace cvt

#endif
