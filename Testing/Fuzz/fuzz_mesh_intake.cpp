// libFuzzer harness of the kernel's mesh intake (issue 16): random point
// counts, coordinates (NaN and infinities included), tet ids (out of range
// included) and scalars go through tetviz::checkMeshInput; what it accepts
// goes on into validation, face and edge adjacency, the interval tree and
// marching tetrahedra. Nothing may crash, leak past ASan or trip UBSan;
// tetviz::Error is the accepted way to refuse an input.
//
// Input layout: byte 0: number of points (mod 64), byte 1: number of tets
// (mod 64), then per point 3 float32 coordinates, per tet 4 int8 ids, per
// point 1 float32 scalar, then 1 float32 isovalue (missing bytes read as 0).
#include "tetviz/contour/IntervalTree.h"
#include "tetviz/contour/MarchingTetrahedra.h"
#include "tetviz/mesh/Adjacency.h"
#include "tetviz/mesh/InputCheck.h"
#include "tetviz/mesh/Validation.h"

#include <cstddef>
#include <cstdint>
#include <cmath>
#include <cstring>
#include <vector>

namespace
{
struct Reader
{
  const std::uint8_t* p;
  std::size_t n;
  std::size_t at = 0;
  template <class T>
  T get()
  {
    T v{};
    if (at + sizeof(T) <= n)
      std::memcpy(&v, p + at, sizeof(T));
    at += sizeof(T);
    return v;
  }
};
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  Reader r{ data, size };
  const int np = r.get<std::uint8_t>() % 64;
  const int nt = r.get<std::uint8_t>() % 64;
  std::vector<float> xyz(3 * np);
  for (auto& x : xyz)
    x = r.get<float>();
  std::vector<tetviz::Id> tets(4 * nt);
  for (auto& t : tets)
    t = r.get<std::int8_t>();
  std::vector<float> s(np);
  for (auto& v : s)
    v = r.get<float>();
  const double iso = r.get<float>();

  tetviz::MeshView mesh;
  mesh.points = tetviz::PointsView(xyz.data(), np);
  mesh.tets = tetviz::TetsView(tets.data(), nt);
  mesh.scalars = tetviz::ScalarView(s.data(), np);
  try
  {
    tetviz::checkMeshInput(mesh);
  }
  catch (const tetviz::Error&)
  {
    return 0; // refused: the only outcome allowed for bad input
  }
  try
  {
    (void)tetviz::validate(mesh);
    const tetviz::FaceAdjacency adj = tetviz::buildFaceAdjacency(mesh.tets, np);
    const tetviz::EdgeTable edges = tetviz::buildEdgeTable(mesh.tets, np);
    tetviz::IntervalTree tree;
    tree.build(mesh);
    tetviz::MarchingTetrahedra mt(mesh, edges, &adj);
    if (std::isfinite(iso))
    {
      (void)mt.extract({ iso }, tree);
      (void)mt.extract({ iso });
    }
  }
  catch (const tetviz::Error&)
  {
    // an algorithm may refuse a degenerate mesh, never crash on it
  }
  return 0;
}
