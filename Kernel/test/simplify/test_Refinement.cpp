// Simplification by Delaunay refinement (thesis 5.3, 5.3.1), checked by brute
// force: every datum is located in the result by exact orientation tests over
// all tets (in (i,j,k) space for grids, as the thesis measures curvilinear
// data), interpolated there, and its error and warping compared with the
// bounds; the result is validated (tetviz::validate in physical space) and its
// faces matched (conformity, boundary faces on the domain's boundary, volume).
#include "tetviz/mesh/Geometry.h"
#include "tetviz/mesh/Validation.h"
#include "tetviz/simplify/Accuracy.h"
#include "tetviz/simplify/Refinement.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

using namespace tetviz;

namespace
{
struct Data
{
  std::vector<double> xyz;
  std::vector<double> f;
  std::array<Id, 3> dims{ { 0, 0, 0 } };
  RefinementDomain domain = RefinementDomain::Scattered;
  Id size() const { return static_cast<Id>(this->f.size()); }
  RefinementInput input() const
  {
    RefinementInput in;
    in.points = PointsView(this->xyz.data(), this->size());
    in.scalars = ScalarView(this->f.data(), this->size());
    in.domain = this->domain;
    in.gridDims = this->dims;
    return in;
  }
  Vec3 p(Id i) const { return { this->xyz[3 * i], this->xyz[3 * i + 1], this->xyz[3 * i + 2] }; }
  /// mesh space: (i,j,k) for grids, physical for scattered data
  Vec3 m(Id i) const
  {
    if (this->domain == RefinementDomain::Scattered)
      return this->p(i);
    return { double(i % this->dims[0]), double((i / this->dims[0]) % this->dims[1]),
      double(i / (this->dims[0] * this->dims[1])) };
  }
};

template <class P, class F>
Data grid(Id ni, Id nj, Id nk, RefinementDomain domain, P pos, F field)
{
  Data d;
  d.dims = { { ni, nj, nk } };
  d.domain = domain;
  for (Id k = 0; k < nk; ++k)
    for (Id j = 0; j < nj; ++j)
      for (Id i = 0; i < ni; ++i)
      {
        const Vec3 x = pos(double(i), double(j), double(k));
        d.xyz.insert(d.xyz.end(), x.begin(), x.end());
        d.f.push_back(field(x));
      }
  return d;
}

double bump(const Vec3& x)
{
  return std::exp(-((x[0] - 1.5) * (x[0] - 1.5) + (x[1] - 1.0) * (x[1] - 1.0) + 2.0 * (x[2] - 0.8) * (x[2] - 0.8)));
}

Data regular()
{
  // anisotropic spacing, x mirrored: a left-handed grid
  return grid(12, 10, 9, RefinementDomain::Regular, [](double i, double j, double k) -> Vec3 {
    return { 3.0 - 0.27 * i, 0.23 * j, 0.2 * k };
  }, bump);
}

/// A 270-degree shell (strongly non-convex): the lifted starting tets invert.
Data curvilinear(Id ni = 7, Id nj = 15, Id nk = 5)
{
  const Id mi = ni - 1, mj = nj - 1;
  return grid(ni, nj, nk, RefinementDomain::Curvilinear, [=](double i, double j, double k) -> Vec3 {
    const double r = 1.0 + 0.6 * i / double(mi), t = 4.7 * j / double(mj);
    return { r * std::cos(t), r * std::sin(t), 0.25 * k + 0.05 * std::sin(j) };
  }, [](const Vec3& x) { return std::sin(2.0 * x[0]) * std::cos(1.5 * x[1]) + 0.5 * x[2]; });
}

Data scattered(int n)
{
  Data d;
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < n; ++i)
  {
    const Vec3 x = { u(rng), u(rng), u(rng) };
    d.xyz.insert(d.xyz.end(), x.begin(), x.end());
    d.f.push_back(std::sin(3 * x[0]) + x[1] * x[1] - std::cos(2 * x[2]));
  }
  for (int i = 0; i < 5; ++i) // exact duplicates (same value)
  {
    d.xyz.insert(d.xyz.end(), d.xyz.begin() + 3 * i, d.xyz.begin() + 3 * i + 3);
    d.f.push_back(d.f[static_cast<std::size_t>(i)]);
  }
  return d;
}

struct Measure
{
  double error = 0, warping = 0;
  Id notFound = 0;
};

/// Brute force: every datum located by exact orientation over all tets (mesh
/// space), interpolated linearly; warping = distance to its warped image.
Measure bruteForce(const Data& d, const std::vector<std::array<Id, 4>>& tets)
{
  double lo = *std::min_element(d.f.begin(), d.f.end()), hi = *std::max_element(d.f.begin(), d.f.end());
  double bl[3], bh[3];
  for (int c = 0; c < 3; ++c)
  {
    bl[c] = bh[c] = d.xyz[static_cast<std::size_t>(c)];
    for (Id i = 0; i < d.size(); ++i)
    {
      bl[c] = std::min(bl[c], d.xyz[static_cast<std::size_t>(3 * i + c)]);
      bh[c] = std::max(bh[c], d.xyz[static_cast<std::size_t>(3 * i + c)]);
    }
  }
  const double diag = std::sqrt((bh[0] - bl[0]) * (bh[0] - bl[0]) + (bh[1] - bl[1]) * (bh[1] - bl[1]) +
    (bh[2] - bl[2]) * (bh[2] - bl[2]));
  Measure m;
  for (Id v = 0; v < d.size(); ++v)
  {
    const Vec3 q = d.m(v);
    bool found = false;
    for (const auto& t : tets)
    {
      const Vec3 a[4] = { d.m(t[0]), d.m(t[1]), d.m(t[2]), d.m(t[3]) };
      const int s = orientationExact(a[0], a[1], a[2], a[3]);
      bool in = s != 0;
      for (int k = 0; k < 4 && in; ++k)
      {
        Vec3 b[4] = { a[0], a[1], a[2], a[3] };
        b[k] = q;
        in = orientationExact(b[0], b[1], b[2], b[3]) * s >= 0;
      }
      if (!in)
        continue;
      double lam[4];
      barycentricCoordinates(a[0], a[1], a[2], a[3], q, lam);
      double fi = 0;
      Vec3 w = { 0, 0, 0 };
      for (int k = 0; k < 4; ++k)
      {
        fi += lam[k] * d.f[static_cast<std::size_t>(t[static_cast<std::size_t>(k)])];
        w = add(w, scale(d.p(t[static_cast<std::size_t>(k)]), lam[k]));
      }
      m.error = std::max(m.error, std::fabs(fi - d.f[static_cast<std::size_t>(v)]) / (hi - lo));
      m.warping = std::max(m.warping, norm(sub(w, d.p(v))) / diag);
      found = true;
      break;
    }
    m.notFound += found ? 0 : 1;
  }
  return m;
}

struct Faces
{
  Id overShared = 0;    ///< faces of more than two tets
  Id strayBoundary = 0; ///< faces of one tet not on the domain's boundary
  Id boundary = 0, internal = 0;
  double volume = 0;    ///< mesh-space volume
};

Faces faces(const Data& d, const std::vector<std::array<Id, 4>>& tets)
{
  std::map<std::array<Id, 3>, int> count;
  Faces r;
  for (const auto& t : tets)
  {
    for (int f = 0; f < 4; ++f)
    {
      std::array<Id, 3> k = { t[kTetFace[f][0]], t[kTetFace[f][1]], t[kTetFace[f][2]] };
      std::sort(k.begin(), k.end());
      ++count[k];
    }
    r.volume += std::fabs(signedVolume(d.m(t[0]), d.m(t[1]), d.m(t[2]), d.m(t[3])));
  }
  for (const auto& kv : count)
  {
    if (kv.second > 2)
      ++r.overShared;
    if (kv.second == 2)
      ++r.internal;
    if (kv.second != 1)
      continue;
    ++r.boundary;
    const Vec3 a = d.m(kv.first[0]), b = d.m(kv.first[1]), c = d.m(kv.first[2]);
    bool onBoundary = false;
    if (d.domain != RefinementDomain::Scattered)
    {
      for (int x = 0; x < 3; ++x)
      {
        const double top = double(d.dims[static_cast<std::size_t>(x)] - 1);
        onBoundary = onBoundary || (a[x] == b[x] && b[x] == c[x] && (a[x] == 0 || a[x] == top));
      }
    }
    else
    {
      int side = 0;
      onBoundary = true;
      for (Id i = 0; i < d.size() && onBoundary; ++i)
      {
        const int s = orientationExact(a, b, c, d.p(i));
        if (s != 0 && side != 0 && s != side)
          onBoundary = false;
        if (s != 0)
          side = s;
      }
    }
    r.strayBoundary += onBoundary ? 0 : 1;
  }
  return r;
}

ValidationReport check(const Data& d, const std::vector<std::array<Id, 4>>& tets)
{
  std::vector<Id> flat;
  for (const auto& t : tets)
    flat.insert(flat.end(), t.begin(), t.end());
  MeshView v;
  v.points = PointsView(d.xyz.data(), d.size());
  v.tets = TetsView(flat.data(), static_cast<Id>(tets.size()));
  v.scalars = ScalarView(d.f.data(), d.size());
  ValidationOptions o;
  o.checkDuplicatePoints = false;
  return validate(v, o);
}

/// The mesh after `k` steps of the history.
std::vector<std::array<Id, 4>> replay(const History& h, std::size_t k)
{
  std::vector<char> alive(h.tets.size(), 0);
  for (Id t : h.initial)
    alive[static_cast<std::size_t>(t)] = 1;
  for (std::size_t s = 0; s < k; ++s)
  {
    for (Id t : h.steps[s].removed)
    {
      EXPECT_TRUE(alive[static_cast<std::size_t>(t)]) << "step " << s << " removes a dead tet";
      alive[static_cast<std::size_t>(t)] = 0;
    }
    for (Id t : h.steps[s].created)
      alive[static_cast<std::size_t>(t)] = 1;
  }
  std::vector<std::array<Id, 4>> out;
  for (std::size_t t = 0; t < alive.size(); ++t)
    if (alive[t])
      out.push_back(h.tets[t]);
  return out;
}

/// First k whose mesh satisfies (e, w).
std::size_t levelStep(const History& h, double e, double w)
{
  for (std::size_t k = 0; k < h.steps.size(); ++k)
    if (h.steps[k].errorBefore <= e && h.steps[k].warpingBefore <= w)
      return k;
  return h.steps.size();
}

std::set<std::array<Id, 4>> canonical(const std::vector<std::array<Id, 4>>& tets)
{
  std::set<std::array<Id, 4>> s;
  for (auto t : tets)
  {
    std::sort(t.begin(), t.end());
    s.insert(t);
  }
  return s;
}

void expectGood(const Data& d, const SimplifiedMesh& r, double eps, double delta)
{
  const ValidationReport v = check(d, r.tets);
  EXPECT_TRUE(v.invertedTets.empty()) << v.summary();
  EXPECT_TRUE(v.zeroVolumeTets.empty()) << v.summary();
  EXPECT_TRUE(v.nonManifoldFaces.empty()) << v.summary();
  EXPECT_TRUE(v.badIndexTets.empty() && v.repeatedVertexTets.empty()) << v.summary();
  const Faces f = faces(d, r.tets);
  EXPECT_EQ(f.overShared, 0);
  EXPECT_EQ(f.strayBoundary, 0) << "boundary faces inside the domain: not conforming";
  if (d.domain != RefinementDomain::Scattered)
    EXPECT_NEAR(f.volume, double((d.dims[0] - 1) * (d.dims[1] - 1) * (d.dims[2] - 1)), 1e-9 * f.volume);
  const Measure m = bruteForce(d, r.tets);
  EXPECT_EQ(m.notFound, 0) << "data outside the mesh";
  EXPECT_LE(m.error, eps * (1 + 1e-9) + 1e-12);
  EXPECT_NEAR(m.error, r.maxError, 1e-9);
  if (d.domain == RefinementDomain::Curvilinear)
  {
    EXPECT_LE(m.warping, delta * (1 + 1e-9) + 1e-12);
    EXPECT_NEAR(m.warping, r.maxWarping, 1e-9);
  }
  // the project's accuracy checker agrees
  const AccuracyReport a = measureAccuracy(PointsView(d.xyz.data(), d.size()), ScalarView(d.f.data(), d.size()),
    r.tets, d.domain == RefinementDomain::Curvilinear ? d.dims : std::array<Id, 3>{ { 0, 0, 0 } });
  EXPECT_NEAR(a.maxError, r.maxError, 1e-9);
  EXPECT_NEAR(a.maxWarping, r.maxWarping, 1e-9);
  EXPECT_EQ(a.outside, 0);
  // the vertex list is the tets' vertex set
  std::set<Id> used;
  for (const auto& t : r.tets)
    used.insert(t.begin(), t.end());
  EXPECT_EQ(std::vector<Id>(used.begin(), used.end()), r.vertices);
}

SimplifyOptions opts(double e, double w, double history = -1.0)
{
  SimplifyOptions o;
  o.maxError = e;
  o.maxWarping = w;
  o.historyError = history;
  o.historyWarping = history;
  return o;
}
} // namespace

TEST(Refinement, RegularMeetsTheBound)
{
  const Data d = regular();
  const SimplifiedMesh r = refineDelaunay(d.input(), opts(0.02, 0.02));
  expectGood(d, r, 0.02, 0.0);
  EXPECT_LT(static_cast<Id>(r.vertices.size()), d.size() / 2);
  EXPECT_EQ(r.maxWarping, 0.0);
}

TEST(Refinement, LinearFieldNeedsOnlyTheStartMesh)
{
  Data d = grid(9, 7, 6, RefinementDomain::Regular, [](double i, double j, double k) -> Vec3 {
    return { 0.5 * i, 0.25 * j, 0.4 * k };
  }, [](const Vec3& x) { return 2 * x[0] - x[1] + 3 * x[2]; });
  const SimplifiedMesh r = refineDelaunay(d.input(), opts(1e-9, 0.0));
  EXPECT_EQ(r.vertices.size(), 8u);
  // the Delaunay of the 8 box corners (cospherical): CGAL's perturbation
  // picks a split into 5 or 6 tets
  EXPECT_TRUE(r.tets.size() == 5 || r.tets.size() == 6) << r.tets.size();
  std::printf("[          ] start mesh of a box: %zu tets\n", r.tets.size());
  expectGood(d, r, 1e-9, 0.0);
}

TEST(Refinement, ScatteredMeetsTheBound)
{
  const Data d = scattered(500);
  const SimplifiedMesh r = refineDelaunay(d.input(), opts(0.03, 0.0));
  expectGood(d, r, 0.03, 0.0);
  EXPECT_LT(static_cast<Id>(r.vertices.size()), d.size());
  for (Id v : r.vertices)
    EXPECT_LT(v, 500) << "a duplicate became a vertex";
}

TEST(Refinement, CurvilinearMeetsBothBounds)
{
  const Data d = curvilinear();
  for (double mu : { 0.02, 0.005 })
  {
    const SimplifiedMesh r = refineDelaunay(d.input(), opts(mu, mu));
    expectGood(d, r, mu, mu);
    EXPECT_LT(static_cast<Id>(r.vertices.size()), d.size());
  }
  // warping only
  const SimplifiedMesh w = refineDelaunay(d.input(), opts(1.0, 0.01));
  expectGood(d, w, 1.0, 0.01);
}

TEST(Refinement, HistoryReplaysEveryLevel)
{
  for (const Data& d : { regular(), curvilinear() })
  {
    const SimplifiedMesh all = refineDelaunay(d.input(), opts(0.05, 0.05, 0.0));
    const History& h = all.history;
    ASSERT_FALSE(h.steps.empty());
    EXPECT_TRUE(h.refinement);
    EXPECT_GT(h.scalarRange, 0.0);
    // the requested level is a prefix of the history
    const std::size_t k5 = levelStep(h, 0.05, 0.05);
    EXPECT_EQ(canonical(replay(h, k5)), canonical(all.tets));
    // the end: error 0
    EXPECT_EQ(h.steps.back().errorAfter, 0.0);
    const auto last = replay(h, h.steps.size());
    EXPECT_LE(bruteForce(d, last).error, 1e-12);
    // a finer level equals a direct run at that level
    for (double mu : { 0.02, 0.01 })
    {
      const SimplifiedMesh direct = refineDelaunay(d.input(), opts(mu, mu));
      const std::size_t k = levelStep(h, mu, mu);
      EXPECT_EQ(canonical(replay(h, k)), canonical(direct.tets)) << "level " << mu;
    }
    // every step: removed then created tets, and the recorded accuracy is the measured one
    for (std::size_t k : { std::size_t(0), std::size_t(1), h.steps.size() / 3, h.steps.size() / 2 })
    {
      const auto mesh = replay(h, k + 1);
      const Measure m = bruteForce(d, mesh);
      EXPECT_NEAR(m.error, h.steps[k].errorAfter, 1e-9) << "step " << k;
      const Faces fk = faces(d, mesh);
      EXPECT_EQ(fk.strayBoundary, 0) << "step " << k;
      EXPECT_EQ(fk.overShared, 0) << "step " << k;
      EXPECT_NEAR(fk.volume, double((d.dims[0] - 1) * (d.dims[1] - 1) * (d.dims[2] - 1)), 1e-9 * fk.volume);
      if (d.domain == RefinementDomain::Curvilinear && std::isfinite(h.steps[k].warpingAfter))
        EXPECT_NEAR(m.warping, h.steps[k].warpingAfter, 1e-9) << "step " << k;
      for (std::size_t s = 0; s < k; ++s)
        EXPECT_EQ(h.steps[s].errorAfter, h.steps[s + 1].errorBefore);
    }
  }
}

TEST(Refinement, BlocksAreConformingAndMeetTheBound)
{
  struct Case
  {
    Data d;
    std::array<int, 3> b;
    double mu;
  };
  const std::vector<Case> cases = {
    { grid(17, 13, 11, RefinementDomain::Regular, [](double i, double j, double k) -> Vec3 {
         return { 0.2 * i, 0.16 * j, 0.18 * k };
       }, bump), { { 3, 2, 2 } }, 0.01 },
    { curvilinear(9, 21, 7), { { 2, 3, 2 } }, 0.01 },
  };
  for (const Case& c : cases)
  {
    BlockDecomposition b;
    b.blocks = c.b;
    b.threads = 2;
    SimplifyOptions o = opts(c.mu, c.mu, c.mu / 4);
    const SimplifiedMesh r = refineDelaunayInBlocks(c.d.input(), o, b);
    expectGood(c.d, r, c.mu, c.mu);
    const Faces f = faces(c.d, r.tets);
    EXPECT_GT(f.internal, 0);
    // the merged history gives the blocks' mesh at the requested level and meets finer ones
    const History& h = r.history;
    EXPECT_EQ(canonical(replay(h, levelStep(h, c.mu, c.mu))), canonical(r.tets));
    const auto fine = replay(h, levelStep(h, c.mu / 4, c.mu / 4));
    const Measure m = bruteForce(c.d, fine);
    EXPECT_LE(m.error, c.mu / 4 * (1 + 1e-9));
    EXPECT_EQ(faces(c.d, fine).strayBoundary, 0);
    // the same threshold in one block: the same bound, usually fewer vertices
    const SimplifiedMesh whole = refineDelaunay(c.d.input(), opts(c.mu, c.mu));
    std::printf("[          ] blocks %dx%dx%d: %zu vertices, %zu tets; whole: %zu vertices, %zu tets\n", c.b[0],
      c.b[1], c.b[2], r.vertices.size(), r.tets.size(), whole.vertices.size(), whole.tets.size());
  }
}

TEST(Refinement, BadInputThrows)
{
  const Data d = regular();
  RefinementInput in = d.input();
  auto throwsWith = [](const RefinementInput& x, const SimplifyOptions& o, const std::string& what) {
    try
    {
      refineDelaunay(x, o);
      ADD_FAILURE() << "no error for " << what;
    }
    catch (const Error& e)
    {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  RefinementInput noScalars = in;
  noScalars.scalars = ScalarView();
  throwsWith(noScalars, opts(0.01, 0.01), "no scalars");
  Data nan = d;
  nan.f[17] = std::nan("");
  throwsWith(nan.input(), opts(0.01, 0.01), "NaN");
  RefinementInput wrong = in;
  wrong.gridDims = { { 12, 10, 8 } };
  throwsWith(wrong, opts(0.01, 0.01), "does not match");
  throwsWith(in, opts(-0.01, 0.01), ">= 0");
  throwsWith(in, opts(0.01, -1), ">= 0");
  Data flat;
  for (int i = 0; i < 20; ++i)
  {
    flat.xyz.insert(flat.xyz.end(), { double(i % 5), double(i / 5), 0.0 });
    flat.f.push_back(i);
  }
  throwsWith(flat.input(), opts(0.01, 0.01), "affinely independent");
  Data three;
  three.xyz = { 0, 0, 0, 1, 0, 0, 0, 1, 0 };
  three.f = { 1, 2, 3 };
  throwsWith(three.input(), opts(0.01, 0.01), "affinely independent");
  EXPECT_THROW(refineDelaunayInBlocks(scattered(50).input(), opts(0.01, 0.01), BlockDecomposition()), Error);
}

TEST(Refinement, MonitorAborts)
{
  const Data d = curvilinear(9, 21, 7);
  Monitor m;
  int calls = 0;
  m.abort = [&]() { return ++calls > 2; };
  EXPECT_THROW(refineDelaunay(d.input(), opts(0.0, 0.0), m), Aborted);
}

// The thesis's Table 5.1: one history down to 0%, every row read from it.
// Prints the figures (no timing assertion); skipped without the data.
namespace
{
std::string dataDir()
{
  std::string dir = std::getenv("TETVIZ_DATA") ? std::getenv("TETVIZ_DATA") : "";
#ifdef TETVIZ_DEFAULT_DATA_DIR
  if (dir.empty())
    dir = TETVIZ_DEFAULT_DATA_DIR;
#endif
  return dir;
}

std::uint32_t be32(std::istream& s)
{
  unsigned char b[4] = { 0, 0, 0, 0 };
  s.read(reinterpret_cast<char*>(b), 4);
  return (std::uint32_t(b[0]) << 24) | (std::uint32_t(b[1]) << 16) | (std::uint32_t(b[2]) << 8) | b[3];
}

double bef(std::istream& s)
{
  const std::uint32_t u = be32(s);
  float f;
  std::memcpy(&f, &u, 4);
  return double(f);
}

/// A single-grid big-endian PLOT3D pair without record markers: the grid
/// (IBlank read and ignored when present) and one function of the q file:
/// 100 density, 153 velocity magnitude.
bool readPlot3d(const std::string& xyzFile, const std::string& qFile, bool iblank, int function, Data& d)
{
  std::ifstream xyz(xyzFile, std::ios::binary), q(qFile, std::ios::binary);
  if (!xyz || !q)
    return false;
  d.domain = RefinementDomain::Curvilinear;
  for (auto& n : d.dims)
    n = be32(xyz);
  const Id n = d.dims[0] * d.dims[1] * d.dims[2];
  d.xyz.resize(static_cast<std::size_t>(3 * n));
  for (int c = 0; c < 3; ++c)
    for (Id i = 0; i < n; ++i)
      d.xyz[static_cast<std::size_t>(3 * i + c)] = bef(xyz);
  (void)iblank;
  for (int k = 0; k < 7; ++k) // dims, fsmach, alpha, re, time
    be32(q);
  std::vector<double> qv(static_cast<std::size_t>(5 * n));
  for (auto& v : qv)
    v = bef(q);
  for (Id i = 0; i < n; ++i)
  {
    const double rho = qv[static_cast<std::size_t>(i)];
    if (function == 100)
      d.f.push_back(rho);
    else
    {
      const double u = qv[static_cast<std::size_t>(n + i)], v = qv[static_cast<std::size_t>(2 * n + i)],
                   w = qv[static_cast<std::size_t>(3 * n + i)];
      d.f.push_back(std::sqrt(u * u + v * v + w * w) / rho);
    }
  }
  return q.good() && xyz.good();
}

void table(const char* name, const Data& d)
{
  const Timer t;
  const SimplifiedMesh r = refineDelaunay(d.input(), opts(0.01, 0.01, 0.0));
  std::printf("[          ] %s: one history to 0%% in %.2f s (%zu steps, %zu history tets, peak %.1f MB)\n", name,
    t.seconds(), r.history.steps.size(), r.history.tets.size(), r.peakBytes / 1048576.0);
  const ValidationReport v = check(d, r.tets);
  EXPECT_TRUE(v.invertedTets.empty()) << v.summary();
  EXPECT_LE(r.maxError, 0.01);
  EXPECT_LE(r.maxWarping, 0.01);
  EXPECT_EQ(faces(d, r.tets).strayBoundary, 0);
  for (double mu : { 4.0, 3.0, 2.0, 1.0, 0.5, 0.2, 0.1, 0.0 })
  {
    const std::size_t k = levelStep(r.history, mu / 100, mu / 100);
    const auto mesh = replay(r.history, k);
    std::set<Id> used;
    for (const auto& tet : mesh)
      used.insert(tet.begin(), tet.end());
    const ValidationReport vr = check(d, mesh);
    const double e = k < r.history.steps.size() ? r.history.steps[k].errorBefore : r.history.steps.back().errorAfter;
    const double w = k < r.history.steps.size() ? r.history.steps[k].warpingBefore : r.history.steps.back().warpingAfter;
    std::printf("[          ] %4.1f%%: %6zu vertices %7zu tets  error %.4f%% warping %.4f%%  inverted %zu flat %zu\n", mu,
      used.size(), mesh.size(), 100 * e, 100 * w, vr.invertedTets.size(), vr.zeroVolumeTets.size());
    EXPECT_LE(e, mu / 100);
    EXPECT_LE(w, mu / 100);
    EXPECT_EQ(faces(d, mesh).strayBoundary, 0);
  }
}

} // namespace

TEST(Refinement, BluntFinTable)
{
  const std::string dir = dataDir();
  Data d;
  if (!readPlot3d(dir + "/bluntfinxyz.bin", dir + "/bluntfinq.bin", false, 100, d))
    GTEST_SKIP() << "Blunt Fin not found in " << dir;
  ASSERT_EQ(d.dims, (std::array<Id, 3>{ { 40, 32, 32 } }));
  table("Blunt Fin (density)", d);
}

TEST(Refinement, PostTable)
{
  const std::string dir = dataDir();
  Data d;
  if (!readPlot3d(dir + "/postxyz.bin", dir + "/postq.bin", true, 153, d))
    GTEST_SKIP() << "Post not found in " << dir;
  ASSERT_EQ(d.dims, (std::array<Id, 3>{ { 38, 76, 38 } }));
  table("Post (velocity magnitude)", d);
}

// A C60-like regular field (Data/generate_data.cxx's, scaled to N^3) refined
// by blocks: a measurement, run by hand (TETVIZ_C60_N=128
// --gtest_also_run_disabled_tests --gtest_filter=*C60Blocks*).
TEST(Refinement, DISABLED_C60Blocks)
{
  const int n = std::getenv("TETVIZ_C60_N") ? std::atoi(std::getenv("TETVIZ_C60_N")) : 64;
  const int nb = std::getenv("TETVIZ_C60_BLOCKS") ? std::atoi(std::getenv("TETVIZ_C60_BLOCKS")) : 4;
  const double phi = 0.5 * (1.0 + std::sqrt(5.0));
  std::vector<Vec3> atoms;
  const Vec3 gen[3] = { { 0.0, 1.0, 3.0 * phi }, { 1.0, 2.0 + phi, 2.0 * phi }, { phi, 2.0, 2.0 * phi + 1.0 } };
  for (const Vec3& g : gen)
    for (int s = 0; s < 8; ++s)
    {
      Vec3 v;
      bool dup = false;
      for (int c = 0; c < 3; ++c)
      {
        dup = dup || (((s >> c) & 1) && g[c] == 0.0);
        v[c] = ((s >> c) & 1) ? -g[c] : g[c];
      }
      if (!dup)
        for (int sh = 0; sh < 3; ++sh)
          atoms.push_back({ v[sh % 3], v[(sh + 1) % 3], v[(sh + 2) % 3] });
    }
  ASSERT_EQ(atoms.size(), 60u);
  const double f = n / 32.0, centre = 0.5 * (n - 1), scale = 11.0 * f / std::sqrt(9.0 * phi + 10.0);
  const double k = 1.0 / (2.0 * 1.2 * f * 1.2 * f);
  for (Vec3& a : atoms)
    for (int c = 0; c < 3; ++c)
      a[c] = centre + scale * a[c];
  Data d = grid(n, n, n, RefinementDomain::Regular, [](double i, double j, double kk) -> Vec3 { return { i, j, kk }; },
    [&](const Vec3& p) {
      double v = 0;
      for (const Vec3& a : atoms)
        v += std::exp(-k * ((p[0] - a[0]) * (p[0] - a[0]) + (p[1] - a[1]) * (p[1] - a[1]) + (p[2] - a[2]) * (p[2] - a[2])));
      return double(static_cast<float>(v < 1e-12 ? 0.0 : v));
    });
  BlockDecomposition b;
  b.blocks = { { nb, nb, nb } };
  b.threads = 2;
  for (double mu : { 4.0, 1.0 })
  {
    SimplifyOptions o = opts(mu / 100, mu / 100);
    o.recordHistory = false;
    const Timer t;
    const SimplifiedMesh r = nb > 1 ? refineDelaunayInBlocks(d.input(), o, b) : refineDelaunay(d.input(), o);
    std::printf("[          ] C60 %d^3, %d^3 blocks, %.1f%%: %zu vertices (%.1f%%), %zu tets, error %.4f%%, %.2f s, peak %.0f MB\n",
      n, nb, mu, r.vertices.size(), 100.0 * r.vertices.size() / d.size(), r.tets.size(), 100 * r.maxError, t.seconds(),
      r.peakBytes / 1048576.0);
    EXPECT_LE(r.maxError, mu / 100);
    EXPECT_EQ(faces(d, r.tets).strayBoundary, 0);
  }
}
