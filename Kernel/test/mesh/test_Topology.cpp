// Kernel topology, validation and gradients against brute force and analytic
// answers (no VTK). Fixed seeds throughout.
#include "tetviz/mesh/Adjacency.h"
#include "tetviz/mesh/Geometry.h"
#include "tetviz/mesh/Gradient.h"
#include "tetviz/mesh/GridSplit.h"
#include "tetviz/mesh/Validation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <set>

using namespace tetviz;

namespace
{
// A Kuhn grid with shuffled point ids, shuffled tets, rotated vertex order
// (keeping orientation) and a random subset removed: an irregular complex.
TetMesh randomMesh(unsigned seed, int n, double keep)
{
  std::mt19937 rng(seed);
  const std::array<Id, 3> dims = { n, n + 1, n + 2 };
  std::vector<Id> tets = splitStructuredGrid(dims, HexSplit::Six);
  const Id np = dims[0] * dims[1] * dims[2];
  std::vector<Id> perm(static_cast<size_t>(np));
  std::iota(perm.begin(), perm.end(), Id(0));
  std::shuffle(perm.begin(), perm.end(), rng);
  TetMesh m;
  m.points.resize(static_cast<size_t>(3 * np));
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  for (Id k = 0; k < dims[2]; ++k)
    for (Id j = 0; j < dims[1]; ++j)
      for (Id i = 0; i < dims[0]; ++i)
      {
        const Id p = perm[i + dims[0] * (j + dims[1] * k)];
        m.points[3 * p] = i + jitter(rng);
        m.points[3 * p + 1] = j + jitter(rng);
        m.points[3 * p + 2] = k + jitter(rng);
      }
  std::uniform_real_distribution<double> u(0, 1);
  const Id nt = static_cast<Id>(tets.size() / 4);
  std::vector<Id> order(static_cast<size_t>(nt));
  std::iota(order.begin(), order.end(), Id(0));
  std::shuffle(order.begin(), order.end(), rng);
  for (Id t : order)
  {
    if (u(rng) > keep)
      continue;
    Id v[4] = { perm[tets[4 * t]], perm[tets[4 * t + 1]], perm[tets[4 * t + 2]], perm[tets[4 * t + 3]] };
    // even permutation (a 3-cycle of the last three) keeps orientation
    const int r = static_cast<int>(rng() % 3);
    for (int s = 0; s < r; ++s)
    {
      const Id a = v[1];
      v[1] = v[2];
      v[2] = v[3];
      v[3] = a;
    }
    m.addTet(v[0], v[1], v[2], v[3]);
  }
  return m;
}

std::array<Id, 3> faceKey(const Id* v, int f)
{
  std::array<Id, 3> k = { v[kTetFace[f][0]], v[kTetFace[f][1]], v[kTetFace[f][2]] };
  std::sort(k.begin(), k.end());
  return k;
}
} // namespace

TEST(Topology, FaceAdjacencyEqualsBruteForce)
{
  for (unsigned seed : { 1u, 2u, 3u })
  {
    const TetMesh mesh = randomMesh(seed, 4, 0.7);
    const MeshView v = mesh.view();
    const FaceAdjacency adj = buildFaceAdjacency(v.tets, v.numberOfPoints());
    const Id nt = v.numberOfTets();
    Id boundary = 0, internalRefs = 0;
    for (Id t = 0; t < nt; ++t)
      for (int f = 0; f < 4; ++f)
      {
        Id expected = FaceAdjacency::kBoundary;
        const auto key = faceKey(v.tets[t], f);
        for (Id s = 0; s < nt; ++s)
          for (int g = 0; g < 4 && s != t; ++g)
            if (faceKey(v.tets[s], g) == key)
              expected = s;
        EXPECT_EQ(adj.neighbor(t, f), expected) << "tet " << t << " face " << f;
        boundary += expected == FaceAdjacency::kBoundary;
        internalRefs += expected >= 0;
      }
    EXPECT_EQ(adj.numberOfBoundaryFaces, boundary);
    EXPECT_EQ(2 * adj.numberOfInternalFaces, internalRefs);
    EXPECT_TRUE(adj.nonManifoldFaces.empty());
    EXPECT_EQ(static_cast<Id>(boundaryFaces(adj).size()), boundary);
  }
}

TEST(Topology, EdgeIdsEqualBruteForce)
{
  const TetMesh mesh = randomMesh(7, 4, 0.8);
  const MeshView v = mesh.view();
  const EdgeTable e = buildEdgeTable(v.tets, v.numberOfPoints());
  std::set<std::pair<Id, Id>> edges;
  for (Id t = 0; t < v.numberOfTets(); ++t)
    for (int k = 0; k < 6; ++k)
    {
      const Id a = v.tets[t][kTetEdge[k][0]], b = v.tets[t][kTetEdge[k][1]];
      edges.insert({ std::min(a, b), std::max(a, b) });
    }
  ASSERT_EQ(e.numberOfEdges(), static_cast<Id>(edges.size()));
  // ids are unique per endpoint pair, and every tet edge maps to its endpoints
  std::map<std::pair<Id, Id>, Id> idOf;
  for (Id id = 0; id < e.numberOfEdges(); ++id)
  {
    const auto key = std::make_pair(e.endpoints[2 * id], e.endpoints[2 * id + 1]);
    EXPECT_LT(key.first, key.second);
    EXPECT_TRUE(idOf.emplace(key, id).second) << "edge listed twice";
  }
  for (Id t = 0; t < v.numberOfTets(); ++t)
    for (int k = 0; k < 6; ++k)
    {
      const Id a = v.tets[t][kTetEdge[k][0]], b = v.tets[t][kTetEdge[k][1]];
      EXPECT_EQ(e.edgeId(t, k), idOf.at({ std::min(a, b), std::max(a, b) }));
    }
}

TEST(Topology, VertexStarsEqualBruteForce)
{
  const TetMesh mesh = randomMesh(11, 3, 0.9);
  const MeshView v = mesh.view();
  const VertexStars s = buildVertexStars(v.tets, v.numberOfPoints());
  for (Id p = 0; p < v.numberOfPoints(); ++p)
  {
    std::vector<Id> expected;
    for (Id t = 0; t < v.numberOfTets(); ++t)
      if (std::count(v.tets[t], v.tets[t] + 4, p))
        expected.push_back(t);
    std::vector<Id> got(s.begin(p), s.end(p));
    EXPECT_EQ(got, expected);
  }
}

TEST(Topology, NonManifoldFaceDetected)
{
  TetMesh m;
  m.addPoint(0, 0, 0);
  m.addPoint(1, 0, 0);
  m.addPoint(0, 1, 0);
  m.addPoint(0, 0, 1);
  m.addPoint(0, 0, -1);
  m.addPoint(0.2, 0.2, 2);
  m.addTet(0, 1, 2, 3);
  m.addTet(0, 2, 1, 4);
  m.addTet(0, 1, 2, 5); // third tet on face (0,1,2)
  const FaceAdjacency adj = buildFaceAdjacency(m.view().tets, m.numberOfPoints());
  ASSERT_EQ(adj.nonManifoldFaces.size(), 1u);
  EXPECT_EQ(adj.nonManifoldFaces[0], (std::array<Id, 3>{ 0, 1, 2 }));
  EXPECT_EQ(adj.neighbor(0, 3), FaceAdjacency::kNonManifold);
  EXPECT_EQ(adj.neighbor(1, 3), FaceAdjacency::kNonManifold);
  EXPECT_EQ(adj.neighbor(2, 3), FaceAdjacency::kNonManifold);
  EXPECT_EQ(adj.numberOfInternalFaces, 0);
}

TEST(Geometry, OrientationMatchesVtkConvention)
{
  // VTK_TETRA: (0,1,2) counter-clockwise seen from point 3 is positive.
  EXPECT_EQ(orientationExact({ 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }), 1);
  EXPECT_EQ(orientationExact({ 0, 0, 0 }, { 0, 1, 0 }, { 1, 0, 0 }, { 0, 0, 1 }), -1);
  // exactly coplanar points that floating point evaluation gets wrong easily
  EXPECT_EQ(orientationExact({ 0.1, 0.1, 0.1 }, { 0.2, 0.2, 0.2 }, { 0.3, 0.3, 0.3 }, { 1, 2, 3 }), 0);
  EXPECT_NEAR(signedVolume({ 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }), 1.0 / 6.0, 1e-15);
  // outward faces: normal of kTetFace[f] points away from vertex f
  const std::array<Vec3, 4> p = { Vec3{ 0, 0, 0 }, Vec3{ 1, 0, 0 }, Vec3{ 0, 1, 0 }, Vec3{ 0, 0, 1 } };
  for (int f = 0; f < 4; ++f)
  {
    const Vec3 n = cross(sub(p[kTetFace[f][1]], p[kTetFace[f][0]]), sub(p[kTetFace[f][2]], p[kTetFace[f][0]]));
    EXPECT_LT(dot(n, sub(p[f], p[kTetFace[f][0]])), 0.0) << "face " << f;
  }
}

TEST(Geometry, SolidAnglesOfCubeCornerAndRegularTet)
{
  // a cube corner subtends 4*pi/8
  EXPECT_NEAR(solidAngle({ 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }), M_PI / 2, 1e-12);
  // regular tetrahedron: 3*acos(1/3) - pi
  const Vec3 a{ 1, 1, 1 }, b{ 1, -1, -1 }, c{ -1, 1, -1 }, d{ -1, -1, 1 };
  EXPECT_NEAR(solidAngle(a, b, c, d), 3 * std::acos(1.0 / 3.0) - M_PI, 1e-12);
  // the four solid angles of any tet sum to less than 2*pi
  EXPECT_LT(solidAngle(a, b, c, d) + solidAngle(b, c, d, a) + solidAngle(c, d, a, b) + solidAngle(d, a, b, c),
    2 * M_PI);
}

TEST(Geometry, BatchedSolidAnglesMatchTheScalarFormulaAndEachOther)
{
  // solidAnglesFromTerms may use a vector atan2 (libmvec): within a few ulp
  // of 2 atan2(num, den), and a value never depends on its batch (the
  // direct contour path batches them, vertexGradients takes them one by one;
  // their gradients are compared bitwise).
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  const std::size_t n = 1003; // not a multiple of the lane count
  std::vector<Vec3> p(4 * n);
  for (Vec3& x : p)
    x = { u(rng), u(rng), u(rng) };
  p[4] = p[5]; // a zero-length edge: 0
  p[8 + 3] = add(p[8 + 1], scale(sub(p[8 + 2], p[8 + 1]), 0.25)); // flat: 0 or 2 pi
  std::vector<double> num(n), den(n), batch(n), reversed(n);
  for (std::size_t i = 0; i < n; ++i)
    solidAngleTerms(p[4 * i], p[4 * i + 1], p[4 * i + 2], p[4 * i + 3], num[i], den[i]);
  solidAnglesFromTerms(num.data(), den.data(), batch.data(), n);
  std::vector<double> rn(num.rbegin(), num.rend()), rd(den.rbegin(), den.rend());
  solidAnglesFromTerms(rn.data(), rd.data(), reversed.data(), n);
  for (std::size_t i = 0; i < n; ++i)
  {
    const double one = solidAngle(p[4 * i], p[4 * i + 1], p[4 * i + 2], p[4 * i + 3]);
    ASSERT_EQ(one, batch[i]) << i; // bitwise
    ASSERT_EQ(reversed[n - 1 - i], batch[i]) << i;
    double scalar = 2.0 * std::atan2(num[i], den[i]);
    if (scalar < 0)
      scalar += 4 * M_PI;
    ASSERT_NEAR(batch[i], scalar, 8 * std::numeric_limits<double>::epsilon() * std::max(1.0, scalar)) << i;
    ASSERT_GE(batch[i], 0.0);
    ASSERT_LE(batch[i], 2 * M_PI);
  }
  EXPECT_EQ(batch[1], 0.0);
  EXPECT_TRUE(batch[2] < 1e-9 || std::fabs(batch[2] - 2 * M_PI) < 1e-9) << batch[2];
}

TEST(Geometry, BatchedGradientsAndSolidAngleTermsAreBitwiseTheScalarOnes)
{
  // tetGradients and solidAngleTermsBatch (vector lanes, the clone this CPU
  // picks) against tetGradient and solidAngleTerms, bitwise, on random tets
  // with degenerate ones mixed in: repeated corners, flat, nearly flat, tiny
  // and huge scales (the degeneracy test's second branch), NaN and infinite
  // coordinates. The direct contour's normals rely on it.
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  const std::size_t n = 2011; // not a multiple of any lane count
  std::vector<std::array<Vec3, 4>> P(n);
  std::vector<std::array<double, 4>> F(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    for (int k = 0; k < 4; ++k)
    {
      P[i][k] = { u(rng), u(rng), u(rng) };
      F[i][k] = u(rng);
    }
    switch (i % 11)
    {
      case 1:
        P[i][2] = P[i][0]; // repeated corner
        break;
      case 2:
        P[i][3] = add(P[i][1], scale(sub(P[i][2], P[i][1]), 0.25)); // flat
        break;
      case 3:
        P[i][3] = add(add(P[i][1], scale(sub(P[i][2], P[i][1]), 0.25)), { 0.0, 0.0, 1e-15 }); // nearly flat
        break;
      case 4:
        for (int k = 0; k < 4; ++k)
          P[i][k] = scale(P[i][k], 1e-120); // rhs below the normal range
        break;
      case 5:
        for (int k = 0; k < 4; ++k)
          P[i][k] = scale(P[i][k], 1e90); // rhs above it
        break;
      case 6:
        P[i][1][0] = i % 2 ? std::numeric_limits<double>::quiet_NaN() : std::numeric_limits<double>::infinity();
        break;
      default:
        break;
    }
  }
  std::vector<double> soa(16 * n);
  TetBatch b;
  for (int k = 0; k < 4; ++k)
  {
    b.x[k] = soa.data() + k * n;
    b.y[k] = soa.data() + (4 + k) * n;
    b.z[k] = soa.data() + (8 + k) * n;
    b.f[k] = soa.data() + (12 + k) * n;
    for (std::size_t i = 0; i < n; ++i)
    {
      soa[k * n + i] = P[i][k][0];
      soa[(4 + k) * n + i] = P[i][k][1];
      soa[(8 + k) * n + i] = P[i][k][2];
      soa[(12 + k) * n + i] = F[i][k];
    }
  }
  std::vector<double> gx(n), gy(n), gz(n), num(n), den(n);
  std::vector<std::int64_t> ok(n);
  tetGradients(b, n, gx.data(), gy.data(), gz.data(), ok.data());
  solidAngleTermsBatch(b, n, num.data(), den.data());
  // NaN against NaN (a NaN's payload may depend on the operand order)
  auto same = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0 || (x != x && y != y); };
  int degenerate = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    Vec3 g;
    const bool good = tetGradient(P[i], F[i], g);
    degenerate += !good;
    ASSERT_EQ(good, ok[i] != 0) << i;
    ASSERT_TRUE(same(g[0], gx[i]) && same(g[1], gy[i]) && same(g[2], gz[i])) << i;
    double nm, dn;
    solidAngleTerms(P[i][0], P[i][1], P[i][2], P[i][3], nm, dn);
    ASSERT_TRUE(same(nm, num[i]) && same(dn, den[i])) << i << ": " << nm << " " << num[i] << ", " << dn << " " << den[i];
  }
  EXPECT_GT(degenerate, static_cast<int>(n / 11) * 3); // the degenerate cases were met
  EXPECT_LT(degenerate, static_cast<int>(n / 2));
}

TEST(Gradient, ExactForLinearFields)
{
  TetMesh mesh = randomMesh(5, 4, 1.0);
  const double g[3] = { 0.5, -2.0, 3.25 };
  mesh.scalars.resize(static_cast<size_t>(mesh.numberOfPoints()));
  for (Id i = 0; i < mesh.numberOfPoints(); ++i)
    mesh.scalars[i] = 1.0 + g[0] * mesh.points[3 * i] + g[1] * mesh.points[3 * i + 1] + g[2] * mesh.points[3 * i + 2];
  const std::vector<double> grad = vertexGradients(mesh.view());
  for (Id i = 0; i < mesh.numberOfPoints(); ++i)
    for (int c = 0; c < 3; ++c)
      ASSERT_NEAR(grad[3 * i + c], g[c], 1e-9) << "point " << i;
  // normalized form (the thesis's) gives the unit direction
  GradientOptions o;
  o.normalizeTetGradients = true;
  const std::vector<double> unit = vertexGradients(mesh.view(), o);
  const double n = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(unit[c], g[c] / n, 1e-9);
}

TEST(Gradient, WeightsAreSolidAngles)
{
  // Two tets sharing vertex 0 with different gradients: the average is
  // weighted by the solid angle at vertex 0.
  TetMesh m;
  m.addPoint(0, 0, 0);
  m.addPoint(1, 0, 0);
  m.addPoint(0, 1, 0);
  m.addPoint(0, 0, 1);
  m.addPoint(0, 0, -3);
  m.addTet(0, 1, 2, 3);
  m.addTet(0, 2, 1, 4);
  m.scalars = { 0, 0, 0, 1, 2 }; // grad (0,0,1) in tet 0, (0,0,-2/3) in tet 1
  const auto grad = vertexGradients(m.view());
  const double w0 = solidAngle({ 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 });
  const double w1 = solidAngle({ 0, 0, 0 }, { 0, 1, 0 }, { 1, 0, 0 }, { 0, 0, -3 });
  EXPECT_NEAR(grad[2], (w0 * 1.0 + w1 * (-2.0 / 3.0)) / (w0 + w1), 1e-12);
  EXPECT_NEAR(grad[0], 0.0, 1e-12);
}

TEST(Validation, EachFindingTriggered)
{
  TetMesh m;
  m.addPoint(0, 0, 0);    // 0
  m.addPoint(1, 0, 0);    // 1
  m.addPoint(0, 1, 0);    // 2
  m.addPoint(0, 0, 1);    // 3
  m.addPoint(1, 1, 0);    // 4 (coplanar with 0,1,2)
  m.addPoint(0, 0, 1);    // 5 duplicate of 3
  m.addPoint(9, 9, 9);    // 6 unused
  m.addPoint(0, 0, -1);   // 7
  m.addPoint(0.3, 0.3, 3); // 8
  m.addTet(0, 1, 2, 3); // ok
  m.addTet(0, 1, 2, 4); // zero volume (and shares face 0,1,2: third tet on it)
  m.addTet(0, 2, 1, 7); // ok
  m.addTet(1, 0, 2, 8); // inverted (and a fourth tet on face 0,1,2)
  m.addTet(0, 0, 2, 5); // repeated vertex
  m.scalars = { 0, 1, 2, 3, 4, std::numeric_limits<double>::quiet_NaN(), 0, 1,
    std::numeric_limits<double>::infinity() };
  const ValidationReport r = validate(m.view());
  EXPECT_EQ(r.zeroVolumeTets, std::vector<Id>{ 1 });
  EXPECT_EQ(r.invertedTets, std::vector<Id>{ 3 });
  EXPECT_EQ(r.repeatedVertexTets, std::vector<Id>{ 4 });
  ASSERT_EQ(r.duplicatePoints.size(), 1u);
  EXPECT_EQ(r.duplicatePoints[0], std::make_pair(Id(5), Id(3)));
  EXPECT_EQ(r.unusedPoints, std::vector<Id>{ 6 });
  EXPECT_EQ(r.nonFiniteScalars, (std::vector<Id>{ 5, 8 }));
  ASSERT_EQ(r.nonManifoldFaces.size(), 1u);
  EXPECT_EQ(r.nonManifoldFaces[0], (std::array<Id, 3>{ 0, 1, 2 }));
  EXPECT_FALSE(r.clean());
  EXPECT_FALSE(r.usable());

  // out-of-range ids are reported, not dereferenced
  TetMesh bad = m;
  bad.addTet(0, 1, 2, 42);
  const ValidationReport rb = validate(bad.view());
  EXPECT_EQ(rb.badIndexTets, std::vector<Id>{ 5 });
  EXPECT_THROW(bad.view().checkIndices(), Error);
}

TEST(Validation, CleanGridIsClean)
{
  TetMesh m = randomMesh(3, 3, 1.0);
  const ValidationReport r = validate(m.view());
  EXPECT_TRUE(r.clean()) << r.summary();
  EXPECT_GT(r.totalVolume, 0.0);
}

TEST(Validation, RepairReorientsAndDropsOnRequest)
{
  TetMesh m;
  m.addPoint(0, 0, 0);
  m.addPoint(1, 0, 0);
  m.addPoint(0, 1, 0);
  m.addPoint(0, 0, 1);
  m.addPoint(1, 1, 0);
  m.addTet(0, 2, 1, 3); // inverted
  m.addTet(0, 1, 2, 4); // zero volume
  m.addTet(0, 1, 2, 3); // ok
  RepairReport rep;
  RepairOptions o;
  TetMesh keep = repair(m.view(), o, rep);
  EXPECT_EQ(rep.reoriented, 1);
  EXPECT_EQ(rep.droppedZeroVolume, 0);
  EXPECT_EQ(keep.numberOfTets(), 3);
  o.dropZeroVolume = true;
  TetMesh fixed = repair(m.view(), o, rep);
  EXPECT_EQ(rep.droppedZeroVolume, 1);
  EXPECT_EQ(fixed.numberOfTets(), 2);
  EXPECT_EQ(rep.sourceTet, (std::vector<Id>{ 0, 2 }));
  const ValidationReport r = validate(fixed.view());
  EXPECT_TRUE(r.invertedTets.empty());
  EXPECT_TRUE(r.zeroVolumeTets.empty());
}

TEST(GridSplit, ConformingPositiveAndVolumePreserving)
{
  for (HexSplit split : { HexSplit::Five, HexSplit::Six })
  {
    const std::array<Id, 3> dims = { 4, 5, 3 };
    std::vector<Id> src;
    const std::vector<Id> tets = splitStructuredGrid(dims, split, {}, &src);
    const Id ncells = 3 * 4 * 2;
    ASSERT_EQ(static_cast<Id>(tets.size() / 4), ncells * static_cast<int>(split));
    TetMesh m;
    for (Id k = 0; k < dims[2]; ++k)
      for (Id j = 0; j < dims[1]; ++j)
        for (Id i = 0; i < dims[0]; ++i)
          m.addPoint(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k));
    m.tets = tets;
    const ValidationReport r = validate(m.view());
    EXPECT_TRUE(r.clean()) << r.summary();
    EXPECT_NEAR(r.totalVolume, static_cast<double>(ncells), 1e-12);
    // conforming: boundary faces are exactly 2 triangles per boundary quad
    const Id quads = 2 * (3 * 4 + 4 * 2 + 3 * 2);
    EXPECT_EQ(r.boundaryFaces, 2 * quads);
    EXPECT_EQ(src.front(), 0);
    EXPECT_EQ(src.back(), ncells - 1);
  }
}

TEST(GridSplit, MaskSkipsCells)
{
  const std::array<Id, 3> dims = { 3, 3, 3 };
  std::vector<unsigned char> mask(8, 1);
  mask[3] = 0;
  std::vector<Id> src;
  const auto tets = splitStructuredGrid(dims, HexSplit::Six, mask, &src);
  EXPECT_EQ(tets.size() / 4, 7u * 6u);
  EXPECT_EQ(std::count(src.begin(), src.end(), Id(3)), 0);
  EXPECT_THROW(splitStructuredGrid(dims, HexSplit::Six, std::vector<unsigned char>(5, 1)), Error);
}

// The pieces of a parallel run: sub-grids at index offsets (sharing their
// boundary point layers) split with the parity of their offset give, mapped
// to whole-grid point ids, exactly the whole grid's tets (as vertex sets);
// without the parity the 5-tet split of an odd-offset piece differs.
TEST(GridSplit, PiecesWithOffsetParityEqualWholeGrid)
{
  const std::array<Id, 3> whole = { 5, 4, 6 };
  using Tet = std::array<Id, 4>;
  auto key = [](Id a, Id b, Id c, Id d) {
    Tet t = { a, b, c, d };
    std::sort(t.begin(), t.end());
    return t;
  };
  for (HexSplit split : { HexSplit::Five, HexSplit::Six })
  {
    std::multiset<Tet> ref;
    const auto all = splitStructuredGrid(whole, split);
    for (size_t t = 0; t < all.size(); t += 4)
      ref.insert(key(all[t], all[t + 1], all[t + 2], all[t + 3]));
    // Point extents along k: [0,2], [2,3], [3,5] (odd and even offsets).
    const Id cuts[4] = { 0, 2, 3, 5 };
    for (bool useParity : { true, false })
    {
      std::multiset<Tet> got;
      for (int p = 0; p < 3; ++p)
      {
        const std::array<Id, 3> dims = { whole[0], whole[1], cuts[p + 1] - cuts[p] + 1 };
        const auto tets = splitStructuredGrid(dims, split, {}, nullptr, silentMonitor(),
          useParity ? static_cast<int>(cuts[p] & 1) : 0);
        const Id shift = cuts[p] * whole[0] * whole[1]; // local id -> whole-grid id
        for (size_t t = 0; t < tets.size(); t += 4)
          got.insert(key(tets[t] + shift, tets[t + 1] + shift, tets[t + 2] + shift, tets[t + 3] + shift));
      }
      if (useParity || split == HexSplit::Six)
        EXPECT_EQ(got, ref) << "split " << static_cast<int>(split) << " parity " << useParity;
      else
        EXPECT_NE(got, ref); // the test can tell a wrong template apart
    }
  }
}

TEST(Monitor, AbortStopsLongWork)
{
  const std::array<Id, 3> dims = { 60, 60, 60 };
  const std::vector<Id> tets = splitStructuredGrid(dims, HexSplit::Six);
  Monitor m;
  int calls = 0;
  m.abort = [&]() { return ++calls > 2; };
  EXPECT_THROW(buildFaceAdjacency(TetsView(tets.data(), static_cast<Id>(tets.size() / 4)), 216000, m), Aborted);
  double last = -1;
  Monitor p;
  p.progress = [&](double f, const char*) {
    EXPECT_GE(f, last);
    last = f;
  };
  buildEdgeTable(TetsView(tets.data(), static_cast<Id>(tets.size() / 4)), 216000, p);
  EXPECT_EQ(last, 1.0);
}
