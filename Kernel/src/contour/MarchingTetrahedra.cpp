// TetViz kernel: Marching Tetrahedra with three-value classification
// (thesis section 2.2, Figures 2.3 and 2.4): the extractor's set-up (exact
// tet orientations, edge owners, packed tet records) and the extract() entry
// points (full scan, interval tree, caller's cell lists). The case table is in
// MarchingTetrahedraCases.cpp, pass 1 in MarchingTetrahedraExtract.cpp, the
// output in MarchingTetrahedraAssembly.cpp.
#include "MarchingTetrahedraInternal.h"

#include "tetviz/mesh/Geometry.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <type_traits>

namespace tetviz
{
using namespace mtdetail;


// ---------------------------------------------------------------- extractor
MarchingTetrahedra::~MarchingTetrahedra() = default;

MarchingTetrahedra::MarchingTetrahedra(const MeshView& mesh, const EdgeTable& edges, const FaceAdjacency* adjacency)
  : Mesh(mesh)
  , Edges(edges)
  , Adjacency(adjacency)
  , Work(new Scratch)
{
  const Id nt = mesh.numberOfTets();
  if (!mesh.hasScalars())
  {
    throw Error("MarchingTetrahedra: the mesh has no scalars");
  }
  if (mesh.scalars.size() < mesh.numberOfPoints())
  {
    throw Error("MarchingTetrahedra: fewer scalars than points");
  }
  if (static_cast<Id>(edges.tetEdges.size()) != 6 * nt)
  {
    throw Error("MarchingTetrahedra: the edge table does not match the mesh");
  }
  if (adjacency && static_cast<Id>(adjacency->neighbors.size()) != 4 * nt)
  {
    throw Error("MarchingTetrahedra: the face adjacency does not match the mesh");
  }
  const Id ne = edges.numberOfEdges();
  // Exact orientation of every tet, once: the case table is for positive
  // tets (negative ones get their triangles reversed), and only zero-volume
  // tets can yield geometrically degenerate triangles (checked per triangle).
  this->Orientation.assign(static_cast<std::size_t>(nt), 1);
  const Id np = mesh.numberOfPoints();
  std::vector<std::uint8_t> usable(static_cast<std::size_t>(nt), 0); // may own edges
  mesh.scalars.visit([&](auto* s, int stride, int comp) {
    tbb::parallel_for(tbb::blocked_range<Id>(0, nt, 4096), [&](const tbb::blocked_range<Id>& r) {
      for (Id t = r.begin(); t != r.end(); ++t)
      {
        const Id* v = mesh.tets[t];
        if (v[0] < 0 || v[1] < 0 || v[2] < 0 || v[3] < 0 || v[0] >= np || v[1] >= np || v[2] >= np || v[3] >= np)
        {
          this->Orientation[t] = kBadTet; // reported as a bad cell by the extraction
          continue;
        }
        const std::array<Vec3, 4> P = mesh.corners(t);
        this->Orientation[t] = static_cast<std::int8_t>(orientationSign(P));
        bool nan = false;
        for (int k = 0; k < 4; ++k)
        {
          nan = nan || isNaN(static_cast<double>(s[v[k] * stride + comp]));
        }
        usable[t] = this->Orientation[t] != 0 && !nan;
      }
    });
  });
  // Edge owners: the smallest usable (non-flat, no NaN, valid) tet around
  // each edge. Such a tet is active whenever the edge is crossed, so it
  // creates the edge's vertex; every other tet finds it in the slot table.
  std::unique_ptr<std::atomic<Id>[]> owner(new std::atomic<Id>[static_cast<std::size_t>(std::max<Id>(ne, 1))]);
  tbb::parallel_for(tbb::blocked_range<Id>(0, ne, 16384), [&](const tbb::blocked_range<Id>& r) {
    for (Id e = r.begin(); e != r.end(); ++e)
      owner[e].store(nt, std::memory_order_relaxed);
  });
  const Id* te = edges.tetEdges.data();
  tbb::parallel_for(tbb::blocked_range<Id>(0, nt, 4096), [&](const tbb::blocked_range<Id>& r) {
    for (Id t = r.begin(); t != r.end(); ++t)
    {
      if (!usable[t])
        continue;
      for (int k = 0; k < 6; ++k)
      {
        const Id e = te[6 * t + k];
        if (e < 0 || e >= ne)
          continue;
        Id cur = owner[e].load(std::memory_order_relaxed);
        while (t < cur && !owner[e].compare_exchange_weak(cur, t, std::memory_order_relaxed))
        {
        }
      }
    }
  });
  this->EdgeMasks.assign(static_cast<std::size_t>(nt), 0);
  tbb::parallel_for(tbb::blocked_range<Id>(0, nt, 4096), [&](const tbb::blocked_range<Id>& r) {
    for (Id t = r.begin(); t != r.end(); ++t)
    {
      std::uint16_t m = 0;
      for (int k = 0; k < 6; ++k)
      {
        const Id e = te[6 * t + k];
        if (e < 0 || e >= ne)
          continue;
        const Id o = owner[e].load(std::memory_order_relaxed);
        if (o < nt)
        {
          m |= static_cast<std::uint16_t>(1u << (8 + k));
          if (o == t)
            m |= static_cast<std::uint16_t>(1u << k);
        }
      }
      this->EdgeMasks[t] = m;
    }
  });
  // Packed per-tet records for the extraction's hot loop (vertices, edge ids,
  // orientation and edge masks in 32 bytes instead of four arrays), when
  // every id fits in 32 bits: one memory access per active cell, two records
  // per cache line.
  static_assert(sizeof(TetRecord) == 32, "TetRecord must be 32 bytes");
  if (np < (Id(1) << 32) && ne < (Id(1) << 32))
  {
    this->Packed.resize(static_cast<std::size_t>(nt));
    tbb::parallel_for(tbb::blocked_range<Id>(0, nt, 8192), [&](const tbb::blocked_range<Id>& r) {
      for (Id t = r.begin(); t != r.end(); ++t)
      {
        TetRecord& rec = this->Packed[t];
        rec = TetRecord();
        const Id* v = mesh.tets[t];
        const Id* e = edges.tetEdges.data() + 6 * t;
        bool wide = this->Orientation[t] == kBadTet;
        Id e0 = e[0];
        for (int k = 1; k < 6; ++k)
          e0 = std::min(e0, e[k]);
        wide = wide || e0 < 0;
        if (!wide)
        {
          rec.v0 = static_cast<std::uint32_t>(v[0]);
          rec.e0 = static_cast<std::uint32_t>(e0);
          for (int k = 1; k < 4; ++k)
          {
            const Id d = v[k] - v[0];
            wide = wide || d < -32768 || d > 32767;
            rec.dv[k - 1] = static_cast<std::int16_t>(d);
          }
          for (int k = 0; k < 6; ++k)
          {
            const Id d = e[k] - e0;
            wide = wide || d > 65535;
            rec.de[k] = static_cast<std::uint16_t>(d);
          }
        }
        rec.orientation = this->Orientation[t];
        rec.masks = this->EdgeMasks[t];
        rec.wide = wide ? 1 : 0;
      }
    });
  }
}

void MarchingTetrahedra::checkGradients() const
{
  if (this->Gradients && static_cast<Id>(this->Gradients->size()) != 3 * this->Mesh.numberOfPoints())
  {
    throw Error("MarchingTetrahedra: gradients must have 3 values per point");
  }
}

namespace
{
// The Isosurface as a sink: appends every isovalue's block to its vectors.
class VectorSink : public IsosurfaceSink
{
public:
  VectorSink(Isosurface& out, bool sources, bool normals, std::size_t values)
    : Out(out)
    , Sources(sources)
    , Normals(normals)
  {
    out = Isosurface();
    out.triangleOffsets.reserve(values + 1);
    out.vertexOffsets.reserve(values + 1);
    out.triangleOffsets.push_back(0);
    out.vertexOffsets.push_back(0);
  }

  IsosurfaceBlock allocate(std::int32_t j, Id nTri, Id nV) override
  {
    Isosurface& o = this->Out;
    const Id t0 = o.numberOfTriangles(), v0 = o.numberOfPoints();
    o.triangles.resize(static_cast<std::size_t>(3 * (t0 + nTri)));
    o.triangleTet.resize(static_cast<std::size_t>(t0 + nTri));
    o.triangleValue.resize(static_cast<std::size_t>(t0 + nTri), j);
    o.points.resize(static_cast<std::size_t>(3 * (v0 + nV)));
    o.vertexValue.resize(static_cast<std::size_t>(v0 + nV), j);
    IsosurfaceBlock b;
    b.points = o.points.data() + 3 * v0;
    b.triangles = o.triangles.data() + 3 * t0;
    b.vertexBase = v0;
    b.triangleTet = o.triangleTet.data() + t0;
    if (this->Sources)
    {
      o.sources.resize(static_cast<std::size_t>(v0 + nV));
      b.sources = o.sources.data() + v0;
    }
    if (this->Normals)
    {
      o.normals.resize(static_cast<std::size_t>(3 * (v0 + nV)));
      b.normals = o.normals.data() + 3 * v0;
    }
    o.triangleOffsets.push_back(t0 + nTri);
    o.vertexOffsets.push_back(v0 + nV);
    return b;
  }

private:
  Isosurface& Out;
  bool Sources;
  bool Normals;
};
} // namespace

Isosurface MarchingTetrahedra::extract(const std::vector<double>& isovalues, const Monitor& m) const
{
  Timer timer;
  Isosurface out;
  VectorSink sink(out, this->Options.computeSources, this->wantsNormals(), isovalues.size());
  out.stats = this->extract(isovalues, static_cast<IsosurfaceSink&>(sink), m);
  out.stats.seconds = timer.seconds();
  return out;
}

Isosurface MarchingTetrahedra::extract(
  const std::vector<double>& isovalues, const IntervalTree& tree, const Monitor& m) const
{
  Timer timer;
  Isosurface out;
  VectorSink sink(out, this->Options.computeSources, this->wantsNormals(), isovalues.size());
  out.stats = this->extract(isovalues, tree, static_cast<IsosurfaceSink&>(sink), m);
  out.stats.seconds = timer.seconds();
  return out;
}

Isosurface MarchingTetrahedra::extract(
  const std::vector<double>& isovalues, const std::vector<std::vector<Id>>& cells, const Monitor& m) const
{
  Timer timer;
  Isosurface out;
  VectorSink sink(out, this->Options.computeSources, this->wantsNormals(), isovalues.size());
  out.stats = this->extract(isovalues, cells, static_cast<IsosurfaceSink&>(sink), m);
  out.stats.seconds = timer.seconds();
  return out;
}

Isosurface extractDirect(const MeshView& mesh, const std::vector<double>& isovalues,
  const DirectExtractOptions& options, const Monitor& m)
{
  Timer timer;
  Isosurface out;
  VectorSink sink(out, options.mt.computeSources, options.normals, isovalues.size());
  out.stats = extractDirect(mesh, isovalues, static_cast<IsosurfaceSink&>(sink), options, m);
  out.stats.seconds = timer.seconds();
  return out;
}

MarchingTetrahedraStats MarchingTetrahedra::extract(
  const std::vector<double>& isovalues, IsosurfaceSink& sink, const Monitor& m) const
{
  Timer timer;
  this->checkGradients();
  std::lock_guard<std::mutex> lock(this->ScratchMutex);
  MarchingTetrahedraStats stats;
  for (std::size_t j = 0; j < isovalues.size(); ++j)
  {
    this->extractOne(isovalues[j], static_cast<std::int32_t>(j), isovalues.size(), nullptr,
      this->Mesh.numberOfTets(), true, sink, stats, m);
  }
  m.report(1.0, "marching tetrahedra");
  stats.seconds = timer.seconds();
  return stats;
}

MarchingTetrahedraStats MarchingTetrahedra::extract(
  const std::vector<double>& isovalues, const IntervalTree& tree, IsosurfaceSink& sink, const Monitor& m) const
{
  Timer timer;
  this->checkGradients();
  std::lock_guard<std::mutex> lock(this->ScratchMutex);
  Scratch& w = *this->Work;
  MarchingTetrahedraStats stats;
  std::vector<Id>& cells = w.cells;
  const Id nt = this->Mesh.numberOfTets();
  const std::size_t nWords = static_cast<std::size_t>((nt + 63) / 64);
  for (std::size_t j = 0; j < isovalues.size(); ++j)
  {
    const double q = isovalues[j];
    if (this->Options.sortActiveCells)
    {
      // ascending cell order: few cells are sorted, many go through a
      // bitmap (O(m/64 + k), no comparison sort), cleared while read
      Id k = 0;
      w.runs.clear();
      tree.visit(q, [&](const Id* run, Id n) {
        w.runs.push_back(IntervalTree::CellRun{ run, n });
        k += n;
      });
      if (static_cast<std::size_t>(k) * 16 < nWords)
      {
        cells.resize(static_cast<std::size_t>(k));
        Id* o = cells.data();
        for (const IntervalTree::CellRun& run : w.runs)
        {
          o = std::copy(run.cells, run.cells + run.count, o);
        }
        std::sort(cells.begin(), cells.end());
      }
      else
      {
        if (w.bits.size() != nWords)
        {
          w.bits.assign(nWords, 0);
        }
        std::uint64_t* bits = w.bits.data();
        // the active cells as bits, then read (and cleared) in order
        bool bad = false;
        for (const IntervalTree::CellRun& run : w.runs)
        {
          for (Id i = 0; i < run.count; ++i)
          {
            const Id c = run.cells[i];
            if (c < 0 || c >= nt)
            {
              bad = true;
              continue;
            }
            bits[c >> 6] |= std::uint64_t(1) << (c & 63);
          }
        }
        cells.resize(static_cast<std::size_t>(k));
        Id* o = cells.data();
        for (std::size_t wd = 0; wd < nWords; ++wd)
        {
          std::uint64_t word = bits[wd];
          if (!word)
          {
            continue;
          }
          bits[wd] = 0;
          while (word)
          {
            *o++ = static_cast<Id>(wd * 64 + static_cast<std::size_t>(__builtin_ctzll(word)));
            word &= word - 1;
          }
        }
        if (bad)
        {
          throw Error("MarchingTetrahedra: the interval tree holds a cell id out of range");
        }
        cells.resize(static_cast<std::size_t>(o - cells.data())); // repeated ids collapse
      }
    }
    else
    {
      tree.query(q, cells);
    }
    this->extractOne(q, static_cast<std::int32_t>(j), isovalues.size(), cells.data(), static_cast<Id>(cells.size()),
      true, sink, stats, m);
  }
  m.report(1.0, "marching tetrahedra");
  stats.seconds = timer.seconds();
  return stats;
}

MarchingTetrahedraStats MarchingTetrahedra::extract(const std::vector<double>& isovalues,
  const std::vector<std::vector<Id>>& cells, IsosurfaceSink& sink, const Monitor& m) const
{
  Timer timer;
  if (!(cells.size() == 1 || cells.size() == isovalues.size()))
  {
    throw Error("MarchingTetrahedra: need one cell list, or one per isovalue");
  }
  this->checkGradients();
  std::lock_guard<std::mutex> lock(this->ScratchMutex);
  Scratch& w = *this->Work;
  MarchingTetrahedraStats stats;
  for (std::size_t j = 0; j < isovalues.size(); ++j)
  {
    const std::vector<Id>& list = cells.size() == 1 ? cells[0] : cells[j];
    const Id* data = list.data();
    if (this->Options.sortActiveCells && !std::is_sorted(list.begin(), list.end()))
    {
      w.sorted = list;
      tbb::parallel_sort(w.sorted.begin(), w.sorted.end());
      data = w.sorted.data();
    }
    this->extractOne(isovalues[j], static_cast<std::int32_t>(j), isovalues.size(), data,
      static_cast<Id>(list.size()), false, sink, stats, m);
  }
  m.report(1.0, "marching tetrahedra");
  stats.seconds = timer.seconds();
  return stats;
}

} // namespace tetviz
