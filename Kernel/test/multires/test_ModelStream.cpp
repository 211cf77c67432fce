// The progressive model stream (thesis 6.2): for a refinement and a decimation
// model, the whole stream reads back to the same uniform levels (every level
// accuracy) and the same fragment DAG error bounds; a file cut at many places
// (inside records and on their boundaries) loads its valid prefix, whose
// finest mesh is the history replayed over the fragments read, and whose
// uniform and focus extractions are conforming; cuts inside the header or
// the coarsest mesh, a flipped byte in a record and a bad magic throw.
#include "tetviz/multires/ModelStream.h"

#include "tetviz/simplify/Decimation.h"
#include "tetviz/simplify/Refinement.h"

#include <gtest/gtest.h>

#include "MultiresTestUtil.h"

#include <cstring>
#include <sstream>

using namespace tetviz;
using namespace tetviz::multirestest;

namespace
{
/// Tets of the streamed model over input point ids.
Tets inputTets(const StreamedModel& s, const std::vector<Id>& ids)
{
  Tets t;
  for (Id i : ids)
  {
    std::array<Id, 4> c;
    for (int k = 0; k < 4; ++k)
      c[k] = s.inputIds[s.model.tets[i][k]];
    t.push_back(c);
  }
  return sorted(t);
}

std::string streamOf(const TetMesh& g, const HistoricalModel& m, const FragmentDag& dag, bool compact = false,
  ModelStreamStats* stats = nullptr)
{
  std::ostringstream out;
  ModelStreamInfo info = streamInfoOf(g, m);
  ModelStreamOptions o;
  o.compact = compact;
  o.chunkBytes = 4096; // small chunks: many prefixes
  o.stats = stats;
  std::vector<Id> flat;
  for (const auto& t : m.tets)
    flat.insert(flat.end(), t.begin(), t.end());
  const std::size_t n = writeModelStream(out, PointsView(g.points.data(), g.numberOfPoints()),
    ScalarView(g.scalars.data(), g.numberOfPoints()), TetsView(flat.data(), m.numberOfTets()), dag, m.stepAccuracy,
    info, nullptr, o);
  EXPECT_EQ(n, out.str().size());
  return out.str();
}

StreamedModel readString(const std::string& bytes)
{
  std::istringstream in(bytes);
  return readModelStream(in);
}

void checkStream(const TetMesh& g, const History& h, double volume, bool compact)
{
  SCOPED_TRACE(compact ? "compact layout" : "plain layout");
  const HistoricalModel m = buildHistoricalModel(h);
  const FragmentDag dag = buildFragmentDag(m);
  const std::string bytes = streamOf(g, m, dag, compact);
  const Id n = static_cast<Id>(h.steps.size());

  // the whole stream: the same levels
  const StreamedModel whole = readString(bytes);
  EXPECT_TRUE(whole.complete);
  EXPECT_EQ(whole.fragmentsRead, n);
  EXPECT_EQ(whole.bytesRead, bytes.size());
  EXPECT_EQ(whole.version, compact ? 3u : 2u);
  EXPECT_EQ(whole.info.refinement, h.refinement);
  EXPECT_EQ(whole.info.scalarName, "f");
  EXPECT_EQ(whole.model.numberOfTets(), m.numberOfTets());
  EXPECT_EQ(whole.model.stepAccuracy, m.stepAccuracy);
  LevelOfDetail a, b;
  a.build(m);
  b.build(whole.model);
  std::vector<Id> ia, ib;
  for (Id t = 0; t < m.numberOfTets(); t += 3)
    for (double mu : { m.born[t], m.dies[t] })
    {
      if (!std::isfinite(mu))
        continue;
      a.extract(mu, ia);
      b.extract(mu, ib);
      Tets ta;
      for (Id i : ia)
        ta.push_back(m.tets[i]);
      ASSERT_EQ(sorted(ta), inputTets(whole, ib)) << "mu " << mu;
    }
  for (Id v = 0; v < static_cast<Id>(whole.inputIds.size()); ++v)
  {
    const Id p = whole.inputIds[v];
    EXPECT_EQ(whole.points[3 * v], g.points[3 * p]);
    EXPECT_EQ(whole.scalars[v], g.scalars[p]);
  }

  // prefixes
  std::size_t baseEnd = 0;
  Id lastFragments = -1;
  int prefixes = 0;
  for (int cut = 1; cut < 40; ++cut)
  {
    const std::size_t at = bytes.size() * cut / 40;
    StreamedModel s;
    try
    {
      s = readString(bytes.substr(0, at));
    }
    catch (const Error& e)
    {
      EXPECT_EQ(baseEnd, 0u) << "a cut after a valid prefix threw: " << e.what();
      EXPECT_NE(std::string(e.what()).find("multires stream"), std::string::npos);
      continue;
    }
    if (baseEnd == 0)
      baseEnd = s.bytesRead;
    ++prefixes;
    EXPECT_FALSE(s.complete);
    EXPECT_LE(s.bytesRead, at);
    EXPECT_GE(s.fragmentsRead, lastFragments);
    lastFragments = s.fragmentsRead;
    // a cut on the prefix's own end reads the same prefix
    EXPECT_EQ(readString(bytes.substr(0, s.bytesRead)).fragmentsRead, s.fragmentsRead);
    const Id F = s.fragmentsRead;
    const FragmentDag d = buildFragmentDag(s.model);
    ASSERT_EQ(d.numberOfFragments(), F);
    SelectiveRefinement sr(d);
    std::vector<Id> out;
    sr.extract([](Id) { return -1.0; }, out);
    // the finest mesh of the prefix: the history replayed over F fragments
    EXPECT_EQ(inputTets(s, out), sorted(historyMesh(h, h.refinement ? F : n - F))) << "cut " << at;
    SCOPED_TRACE("cut at byte " + std::to_string(at) + ", " + std::to_string(F) + " fragments");
    expectConforming(g, inputTets(s, out), volume);
    LevelOfDetail lod;
    lod.build(s.model);
    for (double mu : { 0.0, 0.01, 0.05 })
    {
      lod.extract(mu, out);
      expectConforming(g, inputTets(s, out), volume);
    }
    // a focus: fine near a corner
    sr.extract(
      [&](Id t) {
        const Id v = s.model.tets[t][0];
        return s.points[3 * v] < 0.3 ? 0.0 : 0.05;
      },
      out);
    expectConforming(g, inputTets(s, out), volume);
  }
  EXPECT_GT(prefixes, 25);
  EXPECT_GT(lastFragments, n / 2);

  // damage
  std::string bad = bytes;
  bad[bytes.size() / 2] ^= 0x5A;
  EXPECT_THROW(readString(bad), Error);
  try
  {
    readString(bad);
  }
  catch (const Error& e)
  {
    EXPECT_NE(std::string(e.what()).find("damaged record at byte"), std::string::npos) << e.what();
  }
  bad = bytes;
  bad[5] ^= 0x01; // the magic
  EXPECT_THROW(readString(bad), Error);
  EXPECT_THROW(readString(std::string()), Error);
  // the header and the coarsest mesh are records: length, payload, checksum
  auto recordEnd = [&bytes](std::size_t at) {
    std::uint32_t len;
    std::memcpy(&len, bytes.data() + at, 4);
    return at + 8 + len;
  };
  const std::size_t base = recordEnd(recordEnd(8)); // after the 8-byte magic
  EXPECT_LE(base, baseEnd);
  EXPECT_EQ(readString(bytes.substr(0, base)).fragmentsRead, 0);
  EXPECT_THROW(readString(bytes.substr(0, base - 1)), Error);
  EXPECT_THROW(readString(bytes.substr(0, recordEnd(8))), Error);
  EXPECT_THROW(readString(bytes.substr(0, 10)), Error);
}
} // namespace

TEST(ModelStream, RefinementPrefixesAreCoarserModels)
{
  const TetMesh g = grid(9);
  const History h = refinementHistory(g, 9, 0.05);
  checkStream(g, h, 1.0, false);
  checkStream(g, h, 1.0, true);
}

TEST(ModelStream, DecimationPrefixesAreCoarserModels)
{
  const TetMesh g = grid(7);
  SimplifyOptions o;
  o.maxError = o.maxWarping = 0.0;
  o.historyError = o.historyWarping = 0.1;
  const History h = decimateEdgeCollapse(g.view(), o).history;
  checkStream(g, h, -1.0, false);
  checkStream(g, h, -1.0, true);
}
