// The engine of the Delaunay refinement (thesis 5.3) for one domain.
//
// Mesh: CGAL's Delaunay_triangulation_3 (Epick: exact predicates) in the
// refinement space (physical for scattered data, (i,j,k) for grids), with the
// symbolic perturbation CGAL applies to cospherical points, so that the mesh
// depends on the vertex set only, never on the insertion order. Every cell
// carries a slot id; a slot holds the cell's bucket (an intrusive list of the
// data it contains, through `next`), its history tet and its leaf in a
// tournament tree that keeps, over all live cells, the datum of largest
// priority (ties: smallest input id) and the largest error and warping: the
// mesh's E and W are read at the root, exact and without lazy deletion.
//
// Insertion: find_conflicts from the cell holding the chosen datum (or from
// the inconsistent cell that chose it), insert_in_hole, then only the data of
// the destroyed cells are relocated, by a visibility walk (deterministic:
// first face whose exact orientation is negative; it terminates in a
// Delaunay triangulation) from the last datum's new cell.
//
// A datum on a face or an edge of its cell (an exact orientation is zero)
// belongs to the cell the walk stops in; its value is interpolated on that
// face or edge only, with the vertices sorted by input id, so two cells
// sharing the face, in this run or in the neighbouring block's, give
// bit-identical errors and warping (what keeps block faces conforming).
#include "RefinementCore.h"

#include "tetviz/mesh/Geometry.h"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <string>

namespace tetviz
{
namespace refine_detail
{
namespace
{
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<int, K>;
using Cb = CGAL::Triangulation_cell_base_with_info_3<int, K, CGAL::Delaunay_triangulation_cell_base_3<K>>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
using DT = CGAL::Delaunay_triangulation_3<K, Tds>;
using Point = K::Point_3;
using Cell = DT::Cell_handle;
using Vertex = DT::Vertex_handle;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr Id kNoId = std::numeric_limits<Id>::max();

/// A tournament-tree node: the best candidate below it and the largest
/// error and warping below it.
struct Node
{
  double p = -1.0; ///< priority of the candidate (-1: none; inf: inconsistent cell)
  Id g = kNoId;    ///< its input id (ties)
  int slot = -1;   ///< the cell that chose it
  int d = -1;      ///< its local id
  double e = -kInf;
  double w = -kInf;
};

inline bool better(const Node& a, const Node& b)
{
  return a.p > b.p || (a.p == b.p && a.g < b.g);
}

class Tournament
{
public:
  void reserve(int slots)
  {
    int cap = 1;
    while (cap < slots)
      cap *= 2;
    if (cap <= this->Cap)
      return;
    std::vector<Node> t(static_cast<std::size_t>(2 * cap));
    for (int i = 0; i < this->Cap; ++i)
      t[static_cast<std::size_t>(cap + i)] = this->T[static_cast<std::size_t>(this->Cap + i)];
    this->T.swap(t);
    this->Cap = cap;
    for (int i = cap - 1; i >= 1; --i)
      this->pull(i);
  }
  void set(int slot, const Node& n)
  {
    int i = slot + this->Cap;
    this->T[static_cast<std::size_t>(i)] = n;
    for (i >>= 1; i >= 1; i >>= 1)
      this->pull(i);
  }
  const Node& root() const { return this->T[1]; }
  std::size_t bytes() const { return this->T.capacity() * sizeof(Node); }

private:
  void pull(int i)
  {
    const Node& a = this->T[static_cast<std::size_t>(2 * i)];
    const Node& b = this->T[static_cast<std::size_t>(2 * i + 1)];
    Node r = better(b, a) ? b : a;
    r.e = std::max(a.e, b.e);
    r.w = std::max(a.w, b.w);
    this->T[static_cast<std::size_t>(i)] = r;
  }
  std::vector<Node> T{ std::vector<Node>(2) };
  int Cap = 1;
};

class Engine
{
public:
  explicit Engine(const CoreInput& in)
    : In(in)
    , N(static_cast<int>(in.gid.size()))
  {
  }

  CoreResult run()
  {
    this->start();
    bool snap = false;
    if (this->satisfied(this->In.maxError, this->In.maxWarping))
    {
      this->snapshot();
      snap = true;
    }
    Id steps = 0;
    while (!this->satisfied(this->In.stopError, this->In.stopWarping))
    {
      const Node root = this->Tree.root();
      if (root.d < 0 || !(root.p > 0.0))
        break; // nothing left to insert
      this->insert(root);
      if (!snap && this->satisfied(this->In.maxError, this->In.maxWarping))
      {
        this->snapshot();
        snap = true;
      }
      if ((++steps & 255) == 0)
      {
        if (this->In.aborted && this->In.aborted())
          throw Aborted();
        if (this->In.tick)
          this->In.tick(steps);
      }
    }
    if (!snap)
      this->snapshot();
    this->Out.peakBytes = this->bytes();
    return std::move(this->Out);
  }

private:
  // ------------------------------------------------------------ set-up
  void start()
  {
    const std::size_t n = static_cast<std::size_t>(this->N);
    this->Pts.reserve(n);
    for (const auto& c : this->In.coord)
      this->Pts.emplace_back(c[0], c[1], c[2]);
    this->Next.assign(n, -1);
    this->E.assign(n, 0.0);
    this->W.assign(n, 0.0);
    this->State.assign(n, 0);
    for (int i = 0; i < this->N; ++i)
      if (!this->In.skip.empty() && this->In.skip[static_cast<std::size_t>(i)])
      {
        this->State[static_cast<std::size_t>(i)] = 2;
        ++this->Out.skipped;
      }
    for (int s : this->In.start)
    {
      const Vertex v = this->Dt.insert(this->Pts[static_cast<std::size_t>(s)]);
      v->info() = s;
      this->State[static_cast<std::size_t>(s)] = 1;
    }
    if (this->Dt.dimension() < 3)
      throw Error("refinement: the starting points do not span a volume (fewer than 4 affinely independent points)");
    for (auto c = this->Dt.all_cells_begin(); c != this->Dt.all_cells_end(); ++c)
      c->info() = -1;
    this->Tree.reserve(static_cast<int>(this->Dt.number_of_finite_cells()) + 64);
    for (auto c = this->Dt.finite_cells_begin(); c != this->Dt.finite_cells_end(); ++c)
    {
      const Id h = this->newCell(c);
      if (this->In.recordHistory)
        this->Out.history.initial.push_back(h);
    }
    // bucket every datum in the starting mesh
    Cell hint = this->Dt.finite_cells_begin();
    std::array<int, 4> o{};
    for (int i = 0; i < this->N; ++i)
    {
      if (this->State[static_cast<std::size_t>(i)] != 0)
        continue;
      hint = this->locate(this->Pts[static_cast<std::size_t>(i)], hint, o);
      this->place(i, hint, o);
    }
    for (auto c = this->Dt.finite_cells_begin(); c != this->Dt.finite_cells_end(); ++c)
      this->Tree.set(c->info(), this->cellNode(c->info()));
    this->Out.initialError = std::max(0.0, this->Tree.root().e);
    this->Out.initialWarping = std::max(0.0, this->Tree.root().w);
  }

  /// A slot for a new finite cell, its history tet; returns the tet's history id.
  Id newCell(Cell c)
  {
    int s;
    if (!this->Free.empty())
    {
      s = this->Free.back();
      this->Free.pop_back();
    }
    else
    {
      s = static_cast<int>(this->CellOf.size());
      this->CellOf.emplace_back();
      this->Head.push_back(-1);
      this->Hist.push_back(-1);
      this->Bad.push_back(0);
      this->Tree.reserve(s + 1);
    }
    c->info() = s;
    this->CellOf[static_cast<std::size_t>(s)] = c;
    this->Head[static_cast<std::size_t>(s)] = -1;
    this->Bad[static_cast<std::size_t>(s)] = this->inconsistent(c) ? 1 : 0;
    Id h = -1;
    if (this->In.recordHistory)
    {
      h = static_cast<Id>(this->Out.history.tets.size());
      this->Out.history.tets.push_back(this->tetOf(c));
    }
    this->Hist[static_cast<std::size_t>(s)] = h;
    return h;
  }

  std::array<Id, 4> tetOf(Cell c) const
  {
    std::array<Id, 4> t;
    for (int k = 0; k < 4; ++k)
      t[static_cast<std::size_t>(k)] = this->In.gid[static_cast<std::size_t>(c->vertex(k)->info())];
    if (this->In.handedness < 0)
      std::swap(t[2], t[3]);
    return t;
  }

  /// Curvilinear: the lifted tet is flat or inverted (exact orientation).
  bool inconsistent(Cell c) const
  {
    if (!this->In.curvilinear)
      return false;
    Point p[4];
    for (int k = 0; k < 4; ++k)
    {
      const Id g = this->In.gid[static_cast<std::size_t>(c->vertex(k)->info())];
      p[k] = Point(this->In.physical.coord(g, 0), this->In.physical.coord(g, 1), this->In.physical.coord(g, 2));
    }
    const int o = static_cast<int>(this->Orient(p[0], p[1], p[2], p[3]));
    return o * this->In.handedness <= 0;
  }

  // ------------------------------------------------------------ location
  /// Visibility walk to the cell containing q; o[i] = orientation of q
  /// against face i (all >= 0 on return).
  Cell locate(const Point& q, Cell c, std::array<int, 4>& o) const
  {
    for (int steps = 0; steps < 1000000; ++steps)
    {
      if (this->Dt.is_infinite(c))
        break;
      const Point* v[4] = { &c->vertex(0)->point(), &c->vertex(1)->point(), &c->vertex(2)->point(),
        &c->vertex(3)->point() };
      int out = -1;
      for (int i = 0; i < 4 && out < 0; ++i)
      {
        const Point* a[4] = { v[0], v[1], v[2], v[3] };
        a[i] = &q;
        const int s = static_cast<int>(this->Orient(*a[0], *a[1], *a[2], *a[3]));
        if (s < 0)
          out = i;
        o[static_cast<std::size_t>(i)] = s;
      }
      if (out < 0)
        return c;
      c = c->neighbor(out);
    }
    throw Error("refinement: internal error, a datum could not be located in the mesh (outside the domain?)");
  }

  /// Error and warping of datum d in cell c (orientations o), and its bucket.
  void place(int d, Cell c, const std::array<int, 4>& o)
  {
    int sup[4];
    int ns = 0;
    for (int i = 0; i < 4; ++i)
      if (o[static_cast<std::size_t>(i)] > 0)
        sup[ns++] = c->vertex(i)->info();
    for (int a = 1; a < ns; ++a) // by input id (insertion sort: at most 4)
      for (int b = a; b > 0 && this->In.gid[static_cast<std::size_t>(sup[b])] < this->In.gid[static_cast<std::size_t>(sup[b - 1])]; --b)
        std::swap(sup[b], sup[b - 1]);
    double lam[4] = { 1.0, 0.0, 0.0, 0.0 };
    const Vec3& q = this->In.coord[static_cast<std::size_t>(d)];
    auto X = [this, &sup](int k) -> const Vec3& { return this->In.coord[static_cast<std::size_t>(sup[k])]; };
    if (ns == 4)
    {
      barycentricCoordinates(X(0), X(1), X(2), X(3), q, lam);
    }
    else if (ns == 3)
    {
      const Vec3 n = cross(sub(X(1), X(0)), sub(X(2), X(0)));
      const double nn = dot(n, n);
      lam[1] = dot(cross(sub(q, X(0)), sub(X(2), X(0))), n) / nn;
      lam[2] = dot(cross(sub(X(1), X(0)), sub(q, X(0))), n) / nn;
      lam[0] = 1.0 - lam[1] - lam[2];
    }
    else if (ns == 2)
    {
      const Vec3 e = sub(X(1), X(0));
      lam[1] = dot(sub(q, X(0)), e) / dot(e, e);
      lam[0] = 1.0 - lam[1];
    }
    else if (ns != 1)
    {
      throw Error("refinement: internal error, a datum coincides with no cell");
    }
    const Id gd = this->In.gid[static_cast<std::size_t>(d)];
    double interp = 0.0;
    for (int k = 0; k < ns; ++k)
      interp += lam[k] * this->In.f[this->In.gid[static_cast<std::size_t>(sup[k])]];
    this->E[static_cast<std::size_t>(d)] =
      this->In.range > 0.0 ? std::fabs(this->In.f[gd] - interp) / this->In.range : 0.0;
    if (this->In.curvilinear)
    {
      double w[3] = { 0.0, 0.0, 0.0 };
      for (int k = 0; k < ns; ++k)
      {
        const Id g = this->In.gid[static_cast<std::size_t>(sup[k])];
        for (int a = 0; a < 3; ++a)
          w[a] += lam[k] * this->In.physical.coord(g, a);
      }
      double s2 = 0.0;
      for (int a = 0; a < 3; ++a)
      {
        const double dd = this->In.physical.coord(gd, a) - w[a];
        s2 += dd * dd;
      }
      this->W[static_cast<std::size_t>(d)] = std::sqrt(s2) / this->In.diagonal;
    }
    const int s = c->info();
    this->Next[static_cast<std::size_t>(d)] = this->Head[static_cast<std::size_t>(s)];
    this->Head[static_cast<std::size_t>(s)] = d;
  }

  double priority(int d) const
  {
    return std::max(this->E[static_cast<std::size_t>(d)] * this->In.wError,
      this->W[static_cast<std::size_t>(d)] * this->In.wWarping);
  }

  bool eligibleForBad(int d) const
  {
    return this->In.shared.empty() || !this->In.shared[static_cast<std::size_t>(d)];
  }

  /// The tournament leaf of slot s: its worst datum, its error and warping;
  /// an inconsistent cell has infinite priority and warping as long as it has
  /// a candidate whose insertion destroys it.
  Node cellNode(int s) const
  {
    Node n;
    n.slot = s;
    n.e = 0.0;
    n.w = 0.0;
    Node bad;
    bad.slot = s;
    for (int d = this->Head[static_cast<std::size_t>(s)]; d >= 0; d = this->Next[static_cast<std::size_t>(d)])
    {
      Node x;
      x.p = this->priority(d);
      x.g = this->In.gid[static_cast<std::size_t>(d)];
      x.d = d;
      if (better(x, n))
      {
        n.p = x.p;
        n.g = x.g;
        n.d = d;
      }
      n.e = std::max(n.e, this->E[static_cast<std::size_t>(d)]);
      n.w = std::max(n.w, this->W[static_cast<std::size_t>(d)]);
      if (this->Bad[static_cast<std::size_t>(s)] && this->eligibleForBad(d) && better(x, bad))
        bad = x;
    }
    if (!this->Bad[static_cast<std::size_t>(s)])
      return n;
    if (bad.d < 0)
      bad = this->sphereCandidate(s, false);
    if (bad.d < 0)
      return n; // stuck: nothing nearby destroys it; counted at the snapshot
    n.p = kInf;
    n.g = bad.g;
    n.d = bad.d;
    n.w = kInf;
    return n;
  }

  /// An empty inconsistent cell: the best not-inserted datum inside its
  /// circumsphere (exact test), from the buckets of every cell the ball
  /// meets (breadth-first across the faces whose bounding box meets it).
  Node sphereCandidate(int s, bool anyDatum) const
  {
    const Cell c = this->CellOf[static_cast<std::size_t>(s)];
    const Point o = CGAL::circumcenter(c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(),
      c->vertex(3)->point());
    const double r = std::sqrt(CGAL::squared_distance(o, c->vertex(0)->point())) * (1 + 1e-9) + 1e-12;
    auto meets = [&](Cell x, int i) {
      for (int a = 0; a < 3; ++a)
      {
        double lo = kInf, hi = -kInf;
        for (int k = 1; k < 4; ++k)
        {
          const double v = x->vertex((i + k) & 3)->point()[a];
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
        if (o[a] + r < lo || o[a] - r > hi)
          return false;
      }
      return true;
    };
    Node best;
    ++this->Stamp;
    if (this->Seen.size() < this->CellOf.size())
      this->Seen.resize(this->CellOf.size(), 0);
    std::vector<Cell>& ring = this->Ring;
    ring.clear();
    ring.push_back(c);
    this->Seen[static_cast<std::size_t>(s)] = this->Stamp;
    for (std::size_t b = 0; b < ring.size() && ring.size() < 100000; ++b)
    {
      const Cell x = ring[b];
      for (int d = this->Head[static_cast<std::size_t>(x->info())]; d >= 0; d = this->Next[static_cast<std::size_t>(d)])
      {
        if (!anyDatum && !this->eligibleForBad(d))
          continue;
        Node y;
        y.p = this->priority(d);
        y.g = this->In.gid[static_cast<std::size_t>(d)];
        y.d = d;
        if (better(y, best) &&
          this->Dt.side_of_sphere(c, this->Pts[static_cast<std::size_t>(d)], true) == CGAL::ON_BOUNDED_SIDE)
          best = y;
      }
      for (int i = 0; i < 4; ++i)
      {
        const Cell nb = x->neighbor(i);
        if (this->Dt.is_infinite(nb) || this->Seen[static_cast<std::size_t>(nb->info())] == this->Stamp || !meets(x, i))
          continue;
        this->Seen[static_cast<std::size_t>(nb->info())] = this->Stamp;
        ring.push_back(nb);
      }
    }
    return best;
  }

  bool satisfied(double e, double w) const
  {
    const Node& r = this->Tree.root();
    return r.e <= e && r.w <= w;
  }

  // ------------------------------------------------------------ insertion
  void insert(const Node& chosen)
  {
    const int d = chosen.d;
    const Point& p = this->Pts[static_cast<std::size_t>(d)];
    const Node before = this->Tree.root();
    this->Conflicts.clear();
    this->Boundary.clear();
    this->Dt.find_conflicts(p, this->CellOf[static_cast<std::size_t>(chosen.slot)],
      std::back_inserter(this->Boundary), std::back_inserter(this->Conflicts));
    this->Moved.clear();
    HistoryStep step;
    step.vertex = this->In.gid[static_cast<std::size_t>(d)];
    for (const Cell& c : this->Conflicts)
    {
      const int s = c->info();
      if (s < 0)
        continue;
      for (int x = this->Head[static_cast<std::size_t>(s)]; x >= 0; x = this->Next[static_cast<std::size_t>(x)])
        if (x != d)
          this->Moved.push_back(x);
      if (this->In.recordHistory)
        step.removed.push_back(this->Hist[static_cast<std::size_t>(s)]);
      this->Tree.set(s, Node());
      this->Free.push_back(s);
    }
    const Vertex v = this->Dt.insert_in_hole(
      p, this->Conflicts.begin(), this->Conflicts.end(), this->Boundary[0].first, this->Boundary[0].second);
    v->info() = d;
    this->LastVertex = v;
    this->State[static_cast<std::size_t>(d)] = 1;
    this->Star.clear();
    this->Dt.incident_cells(v, std::back_inserter(this->Star));
    Cell hint;
    for (const Cell& c : this->Star)
    {
      if (this->Dt.is_infinite(c))
      {
        c->info() = -1;
        continue;
      }
      const Id h = this->newCell(c);
      if (this->In.recordHistory)
        step.created.push_back(h);
      hint = c;
    }
    // a datum on the hole's boundary may land in a surviving cell: its leaf
    // changes too
    std::array<int, 4> o{};
    this->Touched.clear();
    for (const Cell& c : this->Star)
      if (c->info() >= 0)
        this->Touched.push_back(c->info());
    const std::size_t fresh = this->Touched.size();
    for (int x : this->Moved)
    {
      hint = this->locate(this->Pts[static_cast<std::size_t>(x)], hint, o);
      this->place(x, hint, o);
      if (std::find(this->Touched.begin() + static_cast<std::ptrdiff_t>(fresh), this->Touched.end(), hint->info()) ==
          this->Touched.end() && !this->isNew(hint))
        this->Touched.push_back(hint->info());
    }
    for (int s : this->Touched)
      this->Tree.set(s, this->cellNode(s));
    const Node& after = this->Tree.root();
    step.errorBefore = std::max(0.0, before.e);
    step.warpingBefore = std::max(0.0, before.w);
    step.errorAfter = std::max(0.0, after.e);
    step.warpingAfter = std::max(0.0, after.w);
    if (this->In.recordHistory)
    {
      this->Out.history.steps.push_back(std::move(step));
      this->Out.levelBefore.push_back(before.p);
    }
  }

  /// Is c a cell of the last insertion's star (incident to its vertex)?
  bool isNew(Cell c) const
  {
    return c->has_vertex(this->LastVertex);
  }

  void snapshot()
  {
    CoreResult& r = this->Out;
    r.tets.clear();
    r.tets.reserve(this->Dt.number_of_finite_cells());
    r.inconsistent = 0;
    r.wishes.clear();
    for (auto c = this->Dt.finite_cells_begin(); c != this->Dt.finite_cells_end(); ++c)
    {
      r.tets.push_back(this->tetOf(c));
      const int s = c->info();
      if (!this->Bad[static_cast<std::size_t>(s)])
        continue;
      ++r.inconsistent;
      // a datum that would refine it, shared ones included (block runs)
      int w = -1;
      for (int d = this->Head[static_cast<std::size_t>(s)]; d >= 0; d = this->Next[static_cast<std::size_t>(d)])
        if (w < 0 || this->priority(d) > this->priority(w))
          w = d;
      if (w < 0)
        w = this->sphereCandidate(s, true).d;
      if (w >= 0)
        r.wishes.push_back(this->In.gid[static_cast<std::size_t>(w)]);
    }
    r.vertices.clear();
    for (auto v = this->Dt.finite_vertices_begin(); v != this->Dt.finite_vertices_end(); ++v)
      r.vertices.push_back(this->In.gid[static_cast<std::size_t>(v->info())]);
    std::sort(r.vertices.begin(), r.vertices.end());
    const Node& root = this->Tree.root();
    r.maxError = std::max(0.0, root.e);
    r.maxWarping = std::max(0.0, root.w);
  }

  std::size_t bytes() const
  {
    const std::size_t n = static_cast<std::size_t>(this->N);
    std::size_t b = n * (sizeof(Point) + sizeof(int) + 2 * sizeof(double) + 1 + sizeof(Id) + sizeof(Vec3));
    b += this->CellOf.capacity() * (sizeof(Cell) + sizeof(int) + sizeof(Id) + 1) + this->Tree.bytes();
    b += this->Dt.tds().cells().capacity() * sizeof(Tds::Cell) +
      this->Dt.tds().vertices().capacity() * sizeof(Tds::Vertex);
    b += this->Out.history.tets.capacity() * sizeof(std::array<Id, 4>);
    for (const HistoryStep& s : this->Out.history.steps)
      b += sizeof(HistoryStep) + (s.removed.capacity() + s.created.capacity()) * sizeof(Id);
    return b;
  }

  const CoreInput& In;
  const int N;
  K::Orientation_3 Orient = K().orientation_3_object();
  DT Dt;
  Vertex LastVertex;
  std::vector<Point> Pts;
  std::vector<int> Next;
  std::vector<double> E, W;
  std::vector<std::uint8_t> State; ///< 0 bucketed, 1 vertex, 2 skipped
  std::vector<Cell> CellOf;
  std::vector<int> Head;
  std::vector<Id> Hist;
  std::vector<std::uint8_t> Bad;
  std::vector<int> Free;
  Tournament Tree;
  std::vector<Cell> Conflicts, Star;
  std::vector<DT::Facet> Boundary;
  std::vector<int> Moved, Touched;
  mutable std::vector<Cell> Ring;
  mutable std::vector<unsigned> Seen;
  mutable unsigned Stamp = 0;
  CoreResult Out;
};
} // namespace

CoreResult runRefinement(const CoreInput& in)
{
  Engine engine(in);
  return engine.run();
}

} // namespace refine_detail
} // namespace tetviz
