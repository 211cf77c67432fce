#include "tetviz/mesh/Validation.h"

#include "tetviz/mesh/Adjacency.h"
#include "tetviz/mesh/Geometry.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace tetviz
{

bool ValidationReport::clean() const
{
  return nonTetCells.empty() && badIndexTets.empty() && repeatedVertexTets.empty() && zeroVolumeTets.empty() &&
    invertedTets.empty() && duplicatePoints.empty() && nonManifoldFaces.empty() && unusedPoints.empty() &&
    nonFiniteScalars.empty();
}

bool ValidationReport::usable() const
{
  return nonTetCells.empty() && badIndexTets.empty() && nonManifoldFaces.empty() && nonFiniteScalars.empty();
}

std::string ValidationReport::summary() const
{
  std::ostringstream s;
  s << "points: " << numberOfPoints << "\n"
    << "tetrahedra: " << numberOfTets << "\n"
    << "boundary faces: " << boundaryFaces << "\n"
    << "internal faces: " << internalFaces << "\n"
    << "total volume: " << totalVolume << "\n"
    << "non-tetrahedral cells: " << nonTetCells.size() << "\n"
    << "tets with out-of-range ids: " << badIndexTets.size() << "\n"
    << "tets with a repeated vertex: " << repeatedVertexTets.size() << "\n"
    << "zero-volume tets: " << zeroVolumeTets.size() << "\n"
    << "inverted tets: " << invertedTets.size() << "\n"
    << "duplicated point positions: " << duplicatePoints.size() << "\n"
    << "faces shared by more than two tets: " << nonManifoldFaces.size() << "\n"
    << "unused points: " << unusedPoints.size() << "\n"
    << "non-finite scalars: " << nonFiniteScalars.size() << "\n";
  return s.str();
}

namespace
{
constexpr Id kBlock = 1 << 16;
}

ValidationReport validate(const MeshView& mesh, const ValidationOptions& options, const Monitor& m)
{
  ValidationReport r;
  const Id np = mesh.numberOfPoints();
  const Id nt = mesh.numberOfTets();
  r.numberOfPoints = np;
  r.numberOfTets = nt;
  if (mesh.points.type != ValueType::Float32 && mesh.points.type != ValueType::Float64)
  {
    throw Error("point coordinates must be float32 or float64");
  }
  if (mesh.hasScalars() && mesh.scalars.count != np)
  {
    std::ostringstream s;
    s << "the scalar field has " << mesh.scalars.count << " values for " << np << " points";
    throw Error(s.str());
  }

  // Per-tet classification: 0 ok, 1 bad index, 2 repeated vertex, 3 zero volume, 4 inverted.
  std::vector<unsigned char> cls(static_cast<size_t>(nt), 0);
  std::vector<double> vol(static_cast<size_t>(nt), 0.0);
  for (Id b0 = 0; b0 < nt; b0 += kBlock)
  {
    m.checkAbort();
    m.report(0.6 * static_cast<double>(b0) / static_cast<double>(nt), "validate tetrahedra");
    const Id b1 = std::min(nt, b0 + kBlock);
    tbb::parallel_for(tbb::blocked_range<Id>(b0, b1, 1024), [&](const tbb::blocked_range<Id>& range) {
      for (Id t = range.begin(); t != range.end(); ++t)
      {
        const Id* v = mesh.tets[t];
        bool bad = false;
        for (int k = 0; k < 4; ++k)
          bad = bad || v[k] < 0 || v[k] >= np;
        if (bad)
        {
          cls[t] = 1;
          continue;
        }
        if (v[0] == v[1] || v[0] == v[2] || v[0] == v[3] || v[1] == v[2] || v[1] == v[3] || v[2] == v[3])
        {
          cls[t] = 2;
          continue;
        }
        const auto c = mesh.corners(t);
        vol[t] = signedVolume(c[0], c[1], c[2], c[3]);
        const int o = orientationExact(c[0], c[1], c[2], c[3]);
        cls[t] = o == 0 ? 3 : (o < 0 ? 4 : 0);
      }
    });
  }
  std::vector<unsigned char> used(static_cast<size_t>(np), 0);
  bool anyBadIndex = false;
  for (Id t = 0; t < nt; ++t)
  {
    switch (cls[t])
    {
      case 1: r.badIndexTets.push_back(t); anyBadIndex = true; continue;
      case 2: r.repeatedVertexTets.push_back(t); break;
      case 3: r.zeroVolumeTets.push_back(t); break;
      case 4: r.invertedTets.push_back(t); break;
      default: break;
    }
    r.totalVolume += vol[t];
    const Id* v = mesh.tets[t];
    for (int k = 0; k < 4; ++k)
      used[v[k]] = 1;
  }
  for (Id i = 0; i < np; ++i)
  {
    if (!used[i])
      r.unusedPoints.push_back(i);
  }

  if (options.checkDuplicatePoints && np > 1)
  {
    m.checkAbort();
    m.report(0.65, "duplicate points");
    std::vector<Id> order(static_cast<size_t>(np));
    std::iota(order.begin(), order.end(), Id(0));
    auto less = [&](Id a, Id b) {
      for (int c = 0; c < 3; ++c)
      {
        const double x = mesh.points.coord(a, c), y = mesh.points.coord(b, c);
        if (x < y)
          return true;
        if (y < x)
          return false;
      }
      return a < b;
    };
    tbb::parallel_sort(order.begin(), order.end(), less);
    auto same = [&](Id a, Id b) {
      return mesh.points.coord(a, 0) == mesh.points.coord(b, 0) && mesh.points.coord(a, 1) == mesh.points.coord(b, 1) &&
        mesh.points.coord(a, 2) == mesh.points.coord(b, 2);
    };
    Id runStart = order[0]; // smallest id of the current run of equal positions
    for (Id i = 1; i < np; ++i)
    {
      if (same(order[i], runStart))
        r.duplicatePoints.emplace_back(order[i], runStart);
      else
        runStart = order[i];
    }
    std::sort(r.duplicatePoints.begin(), r.duplicatePoints.end());
  }

  if (options.checkFaces && !anyBadIndex)
  {
    m.checkAbort();
    m.report(0.75, "faces");
    const FaceAdjacency adj = buildFaceAdjacency(mesh.tets, np);
    r.nonManifoldFaces = adj.nonManifoldFaces;
    r.boundaryFaces = adj.numberOfBoundaryFaces;
    r.internalFaces = adj.numberOfInternalFaces;
  }

  if (options.checkScalars && mesh.hasScalars())
  {
    m.checkAbort();
    m.report(0.95, "scalars");
    mesh.scalars.visit([&](auto* p, int stride, int comp) {
      for (Id i = 0; i < np; ++i)
      {
        if (!std::isfinite(static_cast<double>(p[i * stride + comp])))
          r.nonFiniteScalars.push_back(i);
      }
    });
  }
  m.report(1.0, "validate");
  return r;
}

std::string RepairReport::summary() const
{
  std::ostringstream s;
  s << "reoriented " << reoriented << " inverted tets, dropped " << droppedZeroVolume << " zero-volume tets and "
    << droppedRepeatedVertex << " tets with a repeated vertex";
  return s.str();
}

TetMesh repair(const MeshView& mesh, const RepairOptions& options, RepairReport& report, const Monitor& m)
{
  mesh.checkIndices();
  ValidationOptions vo;
  vo.checkDuplicatePoints = false;
  vo.checkFaces = false;
  vo.checkScalars = false;
  const ValidationReport v = validate(mesh, vo, m);
  report = RepairReport();

  TetMesh out;
  const Id np = mesh.numberOfPoints();
  out.points.resize(static_cast<size_t>(3 * np));
  for (Id i = 0; i < np; ++i)
    for (int c = 0; c < 3; ++c)
      out.points[3 * i + c] = mesh.points.coord(i, c);
  if (mesh.hasScalars())
  {
    out.scalars.resize(static_cast<size_t>(np));
    for (Id i = 0; i < np; ++i)
      out.scalars[i] = mesh.scalars[i];
  }
  std::vector<unsigned char> flag(static_cast<size_t>(mesh.numberOfTets()), 0);
  for (Id t : v.zeroVolumeTets)
    flag[t] = 3;
  for (Id t : v.repeatedVertexTets)
    flag[t] = 2;
  for (Id t : v.invertedTets)
    flag[t] = 4;
  out.tets.reserve(mesh.tets.count * 4);
  for (Id t = 0; t < mesh.numberOfTets(); ++t)
  {
    const Id* q = mesh.tets[t];
    Id a = q[0], b = q[1], c = q[2], d = q[3];
    if (flag[t] == 3 && options.dropZeroVolume)
    {
      ++report.droppedZeroVolume;
      continue;
    }
    if (flag[t] == 2 && options.dropRepeatedVertex)
    {
      ++report.droppedRepeatedVertex;
      continue;
    }
    if (flag[t] == 4 && options.reorientInverted)
    {
      // swap the last two vertices: the same swap for every tet, so a mesh
      // that was consistently inverted stays consistent.
      std::swap(c, d);
      ++report.reoriented;
    }
    out.addTet(a, b, c, d);
    report.sourceTet.push_back(t);
  }
  if (report.reoriented || report.droppedZeroVolume || report.droppedRepeatedVertex)
  {
    m.info("repair: " + report.summary());
  }
  return out;
}

} // namespace tetviz
