#include "Voronoi/MergeCellPieces3D.h"

#include <algorithm>
#include <cmath>

namespace cvt
{

namespace
{

// A plane normalised: |Normal| = 1, inside Normal . x <= Offset.
struct UnitPlane
{
  Eigen::Vector3d Normal;
  double Offset;
};

// A ball around a part's vertices, to skip the vertex loop of outside()
// for parts that lie well inside a plane; computed once per part.
struct Ball
{
  Eigen::Vector3d Centre;
  double Radius;
};

Ball ballAround(const CellPiece3D& part)
{
  if (part.BallRadius < 0.0)
  {
    part.BallCentre = part.Shape.vertexMean();
    part.BallRadius = 0.0;
    for (const Eigen::Vector3d& v : part.Shape.vertices())
    {
      part.BallRadius = std::max(part.BallRadius, (v - part.BallCentre).norm());
    }
  }
  return { part.BallCentre, part.BallRadius };
}

// False only when no vertex within the ball lies more than `depth` outside
// h, as outside() computes it: n . v - o <= n . c - o + |v - c| for unit n,
// and the margin covers the rounding of both sides (relative 1e-13 of the
// magnitudes, some hundred times the unit roundoff), so that skipping the
// exact test never changes its answer.
bool mayReachBeyond(const Ball& b, const UnitPlane& h, double depth)
{
  const double centre = h.Normal.dot(b.Centre) - h.Offset;
  const double margin =
    1e-12 * b.Radius + 1e-13 * (b.Centre.lpNorm<Eigen::Infinity>() + b.Radius + std::abs(h.Offset));
  return !(centre + b.Radius + margin <= depth);
}

// Per thread, reused from cell to cell (Decomposition::index()).
thread_local std::vector<int> ThreadPartOf;
thread_local std::vector<unsigned> ThreadPartStamp;
thread_local unsigned ThreadRound = 0;

// A copy of a polytope's shape without its clipping scratch.
void copyShape(const ConvexPolytope& from, ConvexPolytope& to)
{
  to.clear();
  for (const Eigen::Vector3d& v : from.vertices())
  {
    to.addVertex(v);
  }
  std::vector<int> face;
  for (int f = 0; f < from.numberOfFaces(); ++f)
  {
    face.clear();
    for (int k = from.faceBegin(f); k < from.faceEnd(f); ++k)
    {
      face.push_back(from.faceVertex(k));
    }
    to.addFace(face.data(), static_cast<int>(face.size()), from.faceLabel(f));
  }
}

class Decomposition
{
public:
  Decomposition(const ConvexPolytope& cell, const TetrahedronFaces& faces, double scale,
    const PieceIntegrator& integrate, std::vector<CellPiece3D>& out, std::size_t limit)
    : Limit(limit)
    , PartOf(ThreadPartOf)
    , PartStamp(ThreadPartStamp)
    , Round(ThreadRound)
    , Cell(cell)
    , Faces(faces)
    , Integrate(integrate)
    , Distance(1e-12 * scale)
    , Shallow(1e-7 * scale)
    , Sliver(1e-14 * scale * scale)
    , CutBase(-2 - 4 * static_cast<int>(faces.Planes.size()))
    , Out(out)
  {
  }

  // Splits `pieces` (each in one tetrahedron, distinct, ascending) into
  // face-connected components and emits each as convex parts.
  void run(std::vector<CellPiece3D>& pieces, int depth)
  {
    const int n = static_cast<int>(pieces.size());
    index(pieces);
    // Components in the order of their first piece, labelled before any is
    // decomposed (decompose() re-indexes).
    std::vector<int> componentOf(n, -1), order;
    order.reserve(n);
    std::vector<int> starts;
    for (int seed = 0; seed < n; ++seed)
    {
      if (componentOf[seed] >= 0)
      {
        continue;
      }
      const int c = static_cast<int>(starts.size());
      starts.push_back(static_cast<int>(order.size()));
      order.push_back(seed);
      componentOf[seed] = c;
      for (std::size_t k = starts.back(); k < order.size(); ++k)
      {
        const ConvexPolytope& shape = pieces[order[k]].Shape;
        for (int f = 0; f < shape.numberOfFaces(); ++f)
        {
          const int q = partAcross(shape.faceLabel(f));
          if (q >= 0 && componentOf[q] < 0)
          {
            componentOf[q] = c;
            order.push_back(q);
          }
        }
      }
    }
    starts.push_back(static_cast<int>(order.size()));
    for (std::size_t c = 0; c + 1 < starts.size() && !Aborted; ++c)
    {
      std::sort(order.begin() + starts[c], order.begin() + starts[c + 1]);
      std::vector<CellPiece3D> parts;
      parts.reserve(starts[c + 1] - starts[c]);
      for (int k = starts[c]; k < starts[c + 1]; ++k)
      {
        parts.push_back(std::move(pieces[order[k]]));
      }
      decompose(parts, depth);
    }
  }

  // Whether the output grew past `limit` parts, and the decomposition
  // stopped there (the caller keeps the pieces then).
  bool aborted() const { return Aborted; }

private:
  // One face-connected component: its union if convex, else cut by the
  // plane of its largest boundary face that cuts it, and each side again.
  void decompose(std::vector<CellPiece3D>& parts, int depth)
  {
    ConvexPolytope shape;
    if (Out.size() > Limit)
    {
      // The output only grows: it will have more parts than the pieces,
      // which are then kept instead.
      Aborted = true;
      return;
    }
    if (parts.size() == 1 || Work > WorkBudget)
    {
      for (CellPiece3D& p : parts)
      {
        Out.push_back(std::move(p));
      }
      return;
    }
    if (convexUnion(parts, shape, Distance) || convexUnion(parts, shape, Shallow))
    {
      CellPiece3D merged;
      merged.Shape = std::move(shape);
      for (CellPiece3D& p : parts)
      {
        merged.Moments += p.Moments;
        merged.Volume += p.Volume;
        merged.Tetrahedra.push_back(p.Tetrahedra.front());
      }
      Out.push_back(std::move(merged));
      return;
    }
    if (depth < MaximumDepth)
    {
      for (const UnitPlane& cut : cuts(parts))
      {
        std::vector<CellPiece3D> inside, outside;
        if (split(parts, cut, inside, outside))
        {
          run(inside, depth + 1);
          run(outside, depth + 1);
          return;
        }
      }
    }
    for (CellPiece3D& p : parts) // no cut worked: the parts as they are
    {
      Out.push_back(std::move(p));
    }
  }

  // The parts on either side of `cut` (clipped where they straddle it, and
  // integrated anew); false, leaving `parts` as they were, when a clipped
  // part does not come out closed (rounding at a vertex on the plane).
  bool split(std::vector<CellPiece3D>& parts, const UnitPlane& cut,
    std::vector<CellPiece3D>& inside, std::vector<CellPiece3D>& outside)
  {
    const int inner = addCut(cut), outer = addCut({ -cut.Normal, -cut.Offset });
    std::vector<std::pair<int, CellPiece3D>> halves; // (side, part) of straddling parts
    std::vector<int> side(parts.size(), -1);         // 0 inside, 1 outside, 2 straddles
    for (std::size_t k = 0; k < parts.size(); ++k)
    {
      const CellPiece3D& p = parts[k];
      double lo = INFINITY, hi = -INFINITY;
      for (const Eigen::Vector3d& v : p.Shape.vertices())
      {
        const double d = cut.Normal.dot(v) - cut.Offset;
        lo = std::min(lo, d);
        hi = std::max(hi, d);
      }
      side[k] = hi <= Shallow ? 0 : lo >= -Shallow ? 1 : 2;
      if (side[k] != 2)
      {
        continue;
      }
      const int t = p.Tetrahedra.front();
      for (int s = 0; s < 2; ++s)
      {
        CellPiece3D half;
        half.Shape = p.Shape;
        const int index = s == 0 ? inner : outer;
        if (half.Shape.clip(Cuts[index].Normal, Cuts[index].Offset, cutLabel(index), Distance))
        {
          if (!half.Shape.isClosed())
          {
            return false;
          }
          half.Moments = Integrate(half.Shape, t);
          half.Volume = half.Shape.volume();
          half.Tetrahedra.push_back(t);
          halves.emplace_back(s, std::move(half));
        }
      }
    }
    std::size_t h = 0;
    for (std::size_t k = 0; k < parts.size(); ++k)
    {
      if (side[k] != 2)
      {
        (side[k] == 0 ? inside : outside).push_back(std::move(parts[k]));
        continue;
      }
      // The halves of part k, in order: keep each side sorted by tetrahedron.
      const int t = parts[k].Tetrahedra.front();
      while (h < halves.size() && halves[h].second.Tetrahedra.front() == t)
      {
        (halves[h].first == 0 ? inside : outside).push_back(std::move(halves[h].second));
        ++h;
      }
    }
    return true;
  }

  // Whether the union of `parts` is convex up to dents `depth` deep; if so,
  // `shape` is that union. Every part inside every plane of a face that
  // glues no two parts (then the union lies in C, the cell cut by those
  // planes, up to `depth`), and vol(C) = vol(union) to 1e-11 or, for dents
  // deeper than the strict Distance, short of it by at most the dents'
  // volume (depth times the area of those faces): then C is the union, or
  // the union without its shallow dents.
  bool convexUnion(const std::vector<CellPiece3D>& parts, ConvexPolytope& shape, double depth)
  {
    index(parts);
    // The faces that glue no two parts: their planes are tested against
    // each other (repeats) and against every part.
    long long open = 0;
    for (const CellPiece3D& p : parts)
    {
      for (int f = 0; f < p.Shape.numberOfFaces(); ++f)
      {
        const int label = p.Shape.faceLabel(f);
        open += label < -1 && (isCut(label) || partAcross(label) < 0);
      }
    }
    if (!charge(open * open / 2 + open * static_cast<long long>(parts.size())))
    {
      return false;
    }
    std::vector<UnitPlane> planes;
    double volume = 0.0, area = 0.0;
    for (const CellPiece3D& p : parts)
    {
      volume += p.Volume;
      for (int f = 0; f < p.Shape.numberOfFaces(); ++f)
      {
        const int label = p.Shape.faceLabel(f);
        if (label >= -1 || (!isCut(label) && partAcross(label) >= 0))
        {
          continue; // a Voronoi face, or glued to another part
        }
        const double a = faceArea(p.Shape, f);
        if (a <= Sliver)
        {
          // A sliver left where a cut met the face up to rounding. Leaving
          // a plane out can only make C larger, which the volume test
          // catches.
          continue;
        }
        area += a;
        const UnitPlane h = plane(label);
        bool repeated = false;
        for (const UnitPlane& g : planes)
        {
          repeated = repeated ||
            ((g.Normal - h.Normal).lpNorm<Eigen::Infinity>() <= 1e-12 &&
              std::abs(g.Offset - h.Offset) <= Distance);
        }
        if (!repeated)
        {
          planes.push_back(h);
        }
      }
    }
    for (const UnitPlane& h : planes)
    {
      for (const CellPiece3D& p : parts)
      {
        if (mayReachBeyond(ballAround(p), h, depth) && outside(p.Shape, h) > depth)
        {
          return false;
        }
      }
    }
    shape = Cell;
    for (const UnitPlane& h : planes)
    {
      if (!shape.clip(h.Normal, h.Offset, -1, Distance))
      {
        return false;
      }
    }
    if (!shape.isClosed())
    {
      return false; // the many cuts met a rounding corner case: keep the parts
    }
    const double difference = shape.volume() - volume;
    if (depth <= Distance)
    {
      return std::abs(difference) <= 1e-11 * volume;
    }
    return difference <= 1e-11 * volume && -difference <= depth * area;
  }

  // The planes of the domain-boundary faces of `parts` that cut another
  // part (a reflex edge between them), largest face first.
  std::vector<UnitPlane> cuts(const std::vector<CellPiece3D>& parts)
  {
    long long boundary = 0;
    for (const CellPiece3D& p : parts)
    {
      for (int f = 0; f < p.Shape.numberOfFaces(); ++f)
      {
        const int label = p.Shape.faceLabel(f);
        boundary += isTetrahedronFace(label) && Faces.Neighbors[labelTetrahedron(label)][labelFace(label)] < 0;
      }
    }
    if (!charge(boundary * static_cast<long long>(parts.size())))
    {
      return {};
    }
    std::vector<std::pair<double, UnitPlane>> found;
    for (const CellPiece3D& p : parts)
    {
      for (int f = 0; f < p.Shape.numberOfFaces(); ++f)
      {
        const int label = p.Shape.faceLabel(f);
        if (!isTetrahedronFace(label) ||
          Faces.Neighbors[labelTetrahedron(label)][labelFace(label)] >= 0)
        {
          continue;
        }
        const UnitPlane h = plane(label);
        for (const CellPiece3D& q : parts)
        {
          if (mayReachBeyond(ballAround(q), h, Shallow) && outside(q.Shape, h) > Shallow)
          {
            found.emplace_back(faceArea(p.Shape, f), h);
            break;
          }
        }
      }
    }
    std::stable_sort(found.begin(), found.end(),
      [](const auto& a, const auto& b) { return a.first > b.first; });
    std::vector<UnitPlane> result;
    for (const auto& f : found)
    {
      result.push_back(f.second);
    }
    return result;
  }

  static double faceArea(const ConvexPolytope& shape, int f)
  {
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    const Eigen::Vector3d& a = shape.vertex(shape.faceVertex(shape.faceBegin(f)));
    for (int k = shape.faceBegin(f) + 1; k + 1 < shape.faceEnd(f); ++k)
    {
      normal += (shape.vertex(shape.faceVertex(k)) - a)
                  .cross(shape.vertex(shape.faceVertex(k + 1)) - a);
    }
    return 0.5 * normal.norm();
  }

  // Largest distance of a vertex of `shape` outside h.
  static double outside(const ConvexPolytope& shape, const UnitPlane& h)
  {
    double worst = -INFINITY;
    for (const Eigen::Vector3d& v : shape.vertices())
    {
      worst = std::max(worst, h.Normal.dot(v) - h.Offset);
    }
    return worst;
  }

  bool isCut(int label) const { return label <= CutBase; }
  bool isTetrahedronFace(int label) const { return label <= -2 && label > CutBase; }
  int cutLabel(int index) const { return CutBase - index; }
  int addCut(const UnitPlane& h)
  {
    Cuts.push_back(h);
    return static_cast<int>(Cuts.size()) - 1;
  }

  // Makes partAcross() answer for `parts` (each in a distinct tetrahedron).
  void index(const std::vector<CellPiece3D>& parts)
  {
    if (++Round == 0)
    {
      std::fill(PartStamp.begin(), PartStamp.end(), 0u);
      Round = 1;
    }
    for (std::size_t k = 0; k < parts.size(); ++k)
    {
      const int t = parts[k].Tetrahedra.front();
      if (PartStamp.size() <= static_cast<std::size_t>(t))
      {
        PartStamp.resize(Faces.Neighbors.size(), 0u);
        PartOf.resize(Faces.Neighbors.size());
      }
      PartStamp[t] = Round;
      PartOf[t] = static_cast<int>(k);
    }
  }

  // Among the parts last index()ed, the one across the tetrahedron face
  // `label`, or -1.
  int partAcross(int label) const
  {
    if (!isTetrahedronFace(label))
    {
      return -1;
    }
    const int t = Faces.Neighbors[labelTetrahedron(label)][labelFace(label)];
    return t >= 0 && static_cast<std::size_t>(t) < PartStamp.size() && PartStamp[t] == Round
      ? PartOf[t]
      : -1;
  }

  UnitPlane plane(int label) const
  {
    if (isCut(label))
    {
      return Cuts[CutBase - label];
    }
    const Eigen::Vector4d& p = Faces.Planes[labelTetrahedron(label)][labelFace(label)];
    const double length = p.head<3>().norm();
    return { p.head<3>() / length, p[3] / length };
  }

  // Charges `units` part-plane tests; false once the cell's budget is spent.
  bool charge(long long units)
  {
    Work += units;
    return Work <= WorkBudget;
  }

public:
  long long work() const { return Work; }

private:
  static constexpr int MaximumDepth = 64;
  // Merging only makes the output smaller (fewer, larger convex
  // polyhedra). Against a finely triangulated curved boundary a cell meets
  // hundreds of slightly reflex edges and the tests and cuts grow with the
  // square of its pieces: past this many part-plane tests per cell, the
  // remaining parts are output as they are (convex and exact all the same).
  static constexpr long long WorkBudget = 20000000;
  long long Work = 0;
  std::size_t Limit;
  bool Aborted = false;
  // index(): the part in each tetrahedron, valid where PartStamp is Round.
  std::vector<int>& PartOf;
  std::vector<unsigned>& PartStamp;
  unsigned& Round;
  const ConvexPolytope& Cell;
  const TetrahedronFaces& Faces;
  const PieceIntegrator& Integrate;
  const double Distance; // vertices this far outside a plane count as on it
  const double Shallow;  // dents up to this deep are rounding, not reflex edges
  const double Sliver;   // faces of less area are rounding remains of a cut
  const int CutBase;     // labels <= CutBase are cut planes
  std::vector<UnitPlane> Cuts;
  std::vector<CellPiece3D>& Out;
};

} // namespace

void mergeCellPieces(const ConvexPolytope& cell, const TetrahedronFaces& faces, double scale,
  const PieceIntegrator& integrate, std::vector<CellPiece3D>& pieces)
{
  if (pieces.size() < 2)
  {
    return;
  }
  std::vector<CellPiece3D> out, given(pieces.size());
  for (std::size_t k = 0; k < pieces.size(); ++k)
  {
    copyShape(pieces[k].Shape, given[k].Shape);
    given[k].Moments = pieces[k].Moments;
    given[k].Volume = pieces[k].Volume;
    given[k].Tetrahedra = pieces[k].Tetrahedra;
  }
  Decomposition decomposition(cell, faces, scale, integrate, out, given.size());
  decomposition.run(pieces, 0);
  if (decomposition.aborted() || out.size() > given.size())
  {
    // Cuts (seams on reflex planes) left more parts than there were
    // pieces: the pieces are the better output.
    pieces = std::move(given);
    return;
  }
  // Site order is kept by the caller; order the parts by their first
  // tetrahedron so that the output does not depend on the recursion.
  std::stable_sort(out.begin(), out.end(), [](const CellPiece3D& a, const CellPiece3D& b) {
    return a.Tetrahedra < b.Tetrahedra;
  });
  pieces = std::move(out);
}

} // namespace cvt
