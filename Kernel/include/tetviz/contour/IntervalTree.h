// TetViz kernel: the interval tree of the cell ranges, for output-sensitive
// active-cell search (thesis section 2.2.2, "Selecting Cells by Using
// Interval Trees"; Edelsbrunner's interval tree, see also Preparata-Shamos).
//
// Every tetrahedron sigma_j is given the interval I_j = [a_j, b_j] of the
// minimum and maximum scalar at its four vertices; sigma_j is active for the
// isovalue q iff a_j <= q <= b_j (the span-space query of thesis Figure 2.5).
//
// Structure (exactly the thesis's recursive definition):
//  - X = (x_1 .. x_h) are the sorted distinct extremes of all intervals;
//  - the tree is the balanced binary search tree over X: the node for the
//    sub-sequence (x_lo .. x_hi) has the discriminant d = x_{lo + ceil(n/2) - 1}
//    (n = hi - lo + 1; the root is x_{ceil(h/2)}); its left subtree is built
//    on (x_lo .. d) exclusive and the intervals with b < d, its right subtree
//    on the extremes after d and the intervals with a > d;
//  - the intervals straddling d (a <= d <= b) are attached to the node twice:
//    in AL, sorted by Ascending Left extreme, and in DR, sorted by Descending
//    Right extreme.
// So the tree has exactly h nodes and height floor(log2 h) + 1 (= depth()),
// and every interval is in exactly one AL and one DR list (2m list entries).
//
// Flat storage: all nodes live in one array, indexed by the rank of their
// discriminant in X (so node i has discriminant x_{i+1}, and nodes are in
// ascending discriminant order). All AL lists are consecutive segments of one
// array of cell ids, with the matching left extremes in a parallel array; the
// same for DR with the right extremes. Node i owns AL/DR entries
// [begin, begin + count) of both arrays. A query scan reads the key array
// sequentially and hands out contiguous runs of the id array.
//
// Query (the thesis's visit, iterative), from the root:
//  - q <  d: report AL entries while a <= q (stop at the first a > q), go left;
//  - q >  d: report DR entries while b >= q (stop at the first b < q), go right;
//    (the stop is found by binary search on the sorted keys, so the keys are
//    read O(log) times per visited node and only the reported ids are read);
//  - q == d: report the whole AL list and stop (no interval below or above
//    the node can contain q).
// Children whose subtree holds no interval are stored as -1, so the walk stops
// early; the tree still has its h nodes.
//
// Complexity: build O(m log m) time and O(m) memory (h <= 2m nodes, 2m list
// entries); query O(log h + k) for k reported cells. Build steps: one
// parallel sort ranks the values (the n point values for a mesh, the 2m
// extremes for raw intervals); every later step works on integer ranks:
// per-cell ranges (parallel), node assignment by an arithmetic descent
// (parallel, O(m log h)), AL and DR ordered by a two-key stable counting sort
// (rank, then node: O(m + h), serial), node links O(h). The result does not
// depend on the number of threads. Queries are read-only and may run
// concurrently.
//
// NaN: a cell whose range involves a NaN scalar gets no interval (it is never
// active) and is counted in IntervalTreeStats::skippedIntervals.
#pragma once

#include "tetviz/Core.h"
#include "tetviz/mesh/MeshView.h"

#include <algorithm>
#include <cstddef>
#include <vector>

namespace tetviz
{

struct IntervalTreeStats
{
  Id intervals = 0;        // m: intervals stored (cells with a valid range)
  Id skippedIntervals = 0; // cells with a NaN in their range, not stored
  Id nodes = 0;            // h: distinct extremes = tree nodes
  Id nonEmptyNodes = 0;    // nodes with a non-empty AL/DR list
  int depth = 0;           // levels of the balanced tree: floor(log2 h) + 1
  int listDepth = 0;       // deepest level (1 = root) holding a non-empty list
  Id maxListLength = 0;    // longest AL (= DR) list
  double buildSeconds = 0.0;
  std::size_t memoryBytes = 0;
};

class IntervalTree
{
public:
  static constexpr Id kNoChild = -1;

  /// One tree node. Its AL and DR lists are the entries
  /// [begin, begin + count) of alCells()/alKeys() and drCells()/drKeys().
  struct Node
  {
    double discriminant = 0.0;
    Id begin = 0;
    Id count = 0;
    Id left = kNoChild;  // kNoChild when the left subtree holds no interval
    Id right = kNoChild; // idem
  };

  /// A contiguous run of active cell ids inside AL or DR (a "cell batch").
  struct CellRun
  {
    const Id* cells;
    Id count;
  };

  IntervalTree() = default;

  /// Builds over the tetrahedra of `mesh` (its scalars are required; any
  /// ScalarView element type). Cell ids are tet indices. Multithreaded.
  /// Throws tetviz::Error without scalars, tetviz::Aborted on abort.
  void build(const MeshView& mesh, const Monitor& m = silentMonitor());

  /// Builds over raw intervals [mins[i], maxs[i]], cell id i (i < count).
  /// Throws tetviz::Error when mins[i] > maxs[i].
  void build(const double* mins, const double* maxs, Id count, const Monitor& m = silentMonitor());
  void build(const std::vector<double>& mins, const std::vector<double>& maxs, const Monitor& m = silentMonitor());

  void clear();
  bool empty() const { return this->Nodes.empty(); }

  /// Cells i with mins[i] <= q <= maxs[i], in tree order (root lists first).
  /// `out` is cleared first. O(log h + k).
  void query(double q, std::vector<Id>& out) const;

  /// Number of active cells for q, without copying: O(log h + k) key reads.
  Id count(double q) const;

  /// Calls f(const Id* cells, Id n) once per contiguous run of active cells
  /// (at most one run per visited node, at most depth() runs).
  template <class F>
  void visit(double q, F&& f) const;

  /// The runs of visit(q) as cell batches, each split into pieces of at most
  /// maxRunLength cells (0: no split). `runs` is cleared first. Pointers stay
  /// valid until the tree is rebuilt or cleared. This is what a
  /// vtkScalarTree's GetNumberOfCellBatches / GetCellBatch needs.
  void activeRuns(double q, std::vector<CellRun>& runs, Id maxRunLength = 0) const;

  /// h: number of tree nodes (distinct extremes).
  Id numberOfNodes() const { return static_cast<Id>(this->Nodes.size()); }
  /// m: number of stored intervals.
  Id numberOfIntervals() const { return this->Stats.intervals; }
  /// Levels of the balanced tree, floor(log2 h) + 1 (0 when empty).
  int depth() const { return this->Stats.depth; }
  /// Bytes held by the structure (nodes + AL + DR arrays).
  std::size_t memoryBytes() const;
  const IntervalTreeStats& stats() const { return this->Stats; }
  /// Smallest / largest extreme (x_1 and x_h); 0 when empty.
  double minimum() const { return this->Nodes.empty() ? 0.0 : this->Nodes.front().discriminant; }
  double maximum() const { return this->Nodes.empty() ? 0.0 : this->Nodes.back().discriminant; }

  // --- flat structure, read-only (for batch APIs on top of the tree) ---
  /// Index of the root node, kNoChild when empty.
  Id root() const { return this->Root; }
  const std::vector<Node>& nodes() const { return this->Nodes; }
  /// AL: cell ids, per node ascending by left extreme (ties by cell id).
  const Id* alCells() const { return this->ALCells.data(); }
  /// AL keys: the left extreme a of each AL entry.
  const double* alKeys() const { return this->ALKeys.data(); }
  /// DR: cell ids, per node descending by right extreme (ties by cell id).
  const Id* drCells() const { return this->DRCells.data(); }
  /// DR keys: the right extreme b of each DR entry.
  const double* drKeys() const { return this->DRKeys.data(); }

private:
  // xs: the sorted distinct extremes; lo/hi: rank of each cell's extremes in
  // xs, or kNoChild for a cell without interval.
  void buildFromRanks(const std::vector<double>& xs, const std::vector<Id>& lo, const std::vector<Id>& hi,
    const Monitor& m);

  std::vector<Node> Nodes;
  std::vector<Id> ALCells;
  std::vector<double> ALKeys;
  std::vector<Id> DRCells;
  std::vector<double> DRKeys;
  Id Root = kNoChild;
  IntervalTreeStats Stats;
};

template <class F>
void IntervalTree::visit(double q, F&& f) const
{
  Id node = this->Root;
  if (!(q == q)) // NaN: nothing is active
  {
    return;
  }
  while (node != kNoChild)
  {
    const Node& n = this->Nodes[static_cast<std::size_t>(node)];
    if (q < n.discriminant)
    {
      // AL ascending by a: every entry has b >= d > q, so it is active iff a <= q.
      const double* key = this->ALKeys.data() + n.begin;
      const Id k = static_cast<Id>(std::upper_bound(key, key + n.count, q) - key);
      if (k > 0)
      {
        f(this->ALCells.data() + n.begin, k);
      }
      node = n.left;
    }
    else if (q > n.discriminant)
    {
      // DR descending by b: every entry has a <= d < q, so it is active iff b >= q.
      const double* key = this->DRKeys.data() + n.begin;
      const Id k =
        static_cast<Id>(std::partition_point(key, key + n.count, [q](double b) { return b >= q; }) - key);
      if (k > 0)
      {
        f(this->DRCells.data() + n.begin, k);
      }
      node = n.right;
    }
    else
    {
      if (n.count > 0)
      {
        f(this->ALCells.data() + n.begin, n.count);
      }
      return;
    }
  }
}

} // namespace tetviz
