// The compact layout of the model stream (version 3, docs/MULTIRES_STREAM.md):
// for a refinement and a decimation model it reads back exactly what the
// plain layout reads (every tet with its corners in order, its life interval
// and history steps, the points, scalars, input ids, step accuracies); most
// created tets are coded as (removed tet, corner, permutation); a chunk whose
// bytes are changed (with its checksum made to match, so the decoder itself
// must notice), a wrong record count, a part that does not decompress, or a
// cut inside the header or the coarsest chunk is one tetviz::Error.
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
struct Written
{
  std::string bytes;
  ModelStreamStats stats;
};

Written write(const TetMesh& g, const HistoricalModel& m, bool compact, std::size_t chunkBytes = 4096)
{
  const FragmentDag dag = buildFragmentDag(m);
  std::ostringstream out;
  ModelStreamInfo info = streamInfoOf(g, m);
  info.dataFingerprint = "0123456789abcdef";
  std::vector<Id> flat;
  for (const auto& t : m.tets)
    flat.insert(flat.end(), t.begin(), t.end());
  // input ids other than the points' own: a permutation
  std::vector<Id> ids(static_cast<std::size_t>(g.numberOfPoints()));
  for (Id i = 0; i < g.numberOfPoints(); ++i)
    ids[i] = (i * 7919) % g.numberOfPoints();
  Written w;
  ModelStreamOptions o;
  o.compact = compact;
  o.chunkBytes = chunkBytes;
  o.stats = &w.stats;
  writeModelStream(out, PointsView(g.points.data(), g.numberOfPoints()), ScalarView(g.scalars.data(), g.numberOfPoints()),
    TetsView(flat.data(), m.numberOfTets()), dag, m.stepAccuracy, info, ids.data(), o);
  w.bytes = out.str();
  EXPECT_EQ(w.stats.bytes, w.bytes.size());
  return w;
}

StreamedModel readString(const std::string& bytes)
{
  std::istringstream in(bytes);
  return readModelStream(in);
}

void expectSame(const StreamedModel& a, const StreamedModel& b)
{
  EXPECT_EQ(a.complete, b.complete);
  EXPECT_EQ(a.fragmentsRead, b.fragmentsRead);
  EXPECT_EQ(a.fragmentsInFile, b.fragmentsInFile);
  EXPECT_EQ(a.info.refinement, b.info.refinement);
  EXPECT_EQ(a.info.scalarRange, b.info.scalarRange);
  EXPECT_EQ(a.info.diagonal, b.info.diagonal);
  EXPECT_EQ(a.info.numberOfInputPoints, b.info.numberOfInputPoints);
  EXPECT_EQ(a.info.scalarName, b.info.scalarName);
  EXPECT_EQ(a.info.dataFingerprint, b.info.dataFingerprint);
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.scalars, b.scalars);
  EXPECT_EQ(a.inputIds, b.inputIds);
  EXPECT_EQ(a.model.tets, b.model.tets); // corners in their order
  EXPECT_EQ(a.model.createdBy, b.model.createdBy);
  EXPECT_EQ(a.model.destroyedBy, b.model.destroyedBy);
  EXPECT_EQ(a.model.born, b.model.born);
  EXPECT_EQ(a.model.dies, b.model.dies);
  EXPECT_EQ(a.model.stepAccuracy, b.model.stepAccuracy);
  EXPECT_EQ(a.model.finest, b.model.finest);
  EXPECT_EQ(a.model.coarsest, b.model.coarsest);
}

std::uint32_t fnv(const char* p, std::size_t n)
{
  std::uint32_t h = 2166136261u;
  for (std::size_t i = 0; i < n; ++i)
  {
    h ^= static_cast<unsigned char>(p[i]);
    h *= 16777619u;
  }
  return h;
}

/// Offsets of the records (length field) after the magic: header, chunks.
std::vector<std::size_t> records(const std::string& b)
{
  std::vector<std::size_t> r;
  for (std::size_t at = 8; at + 4 <= b.size();)
  {
    std::uint32_t n;
    std::memcpy(&n, b.data() + at, 4);
    if (n == 0xFFFFFFFFu)
      break;
    r.push_back(at);
    at += 8 + n;
  }
  return r;
}

/// Recomputes the checksum of the record at `at` (after its payload changed).
void reseal(std::string& b, std::size_t at)
{
  std::uint32_t n;
  std::memcpy(&n, b.data() + at, 4);
  const std::uint32_t sum = fnv(b.data() + at + 4, n);
  std::memcpy(&b[at + 4 + n], &sum, 4);
}

std::string errorOf(const std::string& bytes)
{
  try
  {
    readString(bytes);
  }
  catch (const Error& e)
  {
    return e.what();
  }
  return std::string();
}

void checkCompact(const TetMesh& g, const History& h, double volume)
{
  const HistoricalModel m = buildHistoricalModel(h);
  const Written plain = write(g, m, false);
  const Written compact = write(g, m, true);
  const StreamedModel a = readString(plain.bytes), b = readString(compact.bytes);
  EXPECT_EQ(b.version, 3u);
  ASSERT_TRUE(b.complete);
  expectSame(a, b);
  // the input ids are the writer's permutation of the grid's points
  std::vector<Id> inv(static_cast<std::size_t>(g.numberOfPoints()));
  for (Id i = 0; i < g.numberOfPoints(); ++i)
    inv[(i * 7919) % g.numberOfPoints()] = i;
  for (Id v = 0; v < static_cast<Id>(b.inputIds.size()); ++v)
  {
    const Id p = inv[b.inputIds[v]];
    ASSERT_EQ(b.scalars[v], g.scalars[p]);
    ASSERT_EQ(b.points[3 * v + 2], g.points[3 * p + 2]);
  }
  EXPECT_EQ(compact.stats.codedTets + compact.stats.explicitTets, m.numberOfTets());
  EXPECT_GT(compact.stats.chunks, 3);
  // the coarsest mesh is all explicit; nearly every later tet is coded
  EXPECT_GT(compact.stats.codedTets, m.numberOfTets() * 3 / 4) << compact.stats.explicitTets << " explicit";
  EXPECT_LT(compact.bytes.size() * 2, plain.bytes.size());
  std::printf("%s model: %lld tets, plain %zu B, compact %zu B in %lld chunks, %lld tets explicit\n",
    m.refinement ? "refinement" : "decimation", static_cast<long long>(m.numberOfTets()), plain.bytes.size(),
    compact.bytes.size(), static_cast<long long>(compact.stats.chunks), static_cast<long long>(compact.stats.explicitTets));
  // one big chunk reads the same
  expectSame(a, readString(write(g, m, true, std::size_t(1) << 24).bytes));

  // prefixes: cut at every chunk boundary and inside each chunk: the model
  // up to the last whole chunk, conforming
  const std::vector<std::size_t> rec = records(compact.bytes);
  ASSERT_GE(rec.size(), 3u);
  Id last = -1;
  for (std::size_t k = 2; k <= rec.size(); ++k)
  {
    const std::size_t boundary = k < rec.size() ? rec[k] : compact.bytes.size() - 4;
    for (const std::size_t cut : { boundary - (boundary - rec[k - 1]) / 2, boundary })
    {
      if (k == 2 && cut != boundary)
        continue; // inside the coarsest chunk: below
      SCOPED_TRACE("cut at byte " + std::to_string(cut));
      const StreamedModel s = readString(compact.bytes.substr(0, cut));
      EXPECT_FALSE(s.complete);
      const bool whole = cut == boundary;
      EXPECT_EQ(s.bytesRead, whole ? cut : rec[k - 1]);
      EXPECT_GE(s.fragmentsRead, last);
      if (whole)
        last = s.fragmentsRead;
      // the same as the plain stream cut after as many fragments
      const std::vector<std::size_t> prec = records(plain.bytes);
      const std::size_t pcut = 2 + s.fragmentsRead < static_cast<Id>(prec.size()) ? prec[2 + s.fragmentsRead]
                                                                                 : plain.bytes.size() - 4;
      const StreamedModel p = readString(plain.bytes.substr(0, pcut));
      expectSame(p, s);
      LevelOfDetail lod;
      lod.build(s.model);
      std::vector<Id> out;
      for (double mu : { 0.0, 0.02 })
      {
        lod.extract(mu, out);
        Tets t;
        for (Id i : out)
        {
          std::array<Id, 4> c;
          for (int q = 0; q < 4; ++q)
            c[q] = s.model.tets[i][q];
          t.push_back(c);
        }
        // over stream vertices: map to the grid through the writer's permutation
        Tets onGrid;
        for (const auto& c : t)
          onGrid.push_back({ inv[s.inputIds[c[0]]], inv[s.inputIds[c[1]]], inv[s.inputIds[c[2]]], inv[s.inputIds[c[3]]] });
        expectConforming(g, sorted(onGrid), volume);
      }
    }
  }
  EXPECT_EQ(last, a.fragmentsRead) << "the last chunk's end holds every fragment";
  // inside the header and the coarsest chunk: errors
  EXPECT_NE(errorOf(compact.bytes.substr(0, rec[1] - 3)).find("ends inside its header"), std::string::npos);
  EXPECT_NE(errorOf(compact.bytes.substr(0, rec[2] - 3)).find("coarsest mesh"), std::string::npos);

  // damage with a matching checksum: the decoder must notice
  std::string bad = compact.bytes;
  bad[rec[3] + 4 + 4] ^= 0x01; // the chunk's record count
  reseal(bad, rec[3]);
  EXPECT_NE(errorOf(bad).find("damaged record at byte " + std::to_string(rec[3])), std::string::npos) << errorOf(bad);
  bad = compact.bytes;
  bad[rec[3] + 4 + 12] ^= 0x08; // the first part's raw size
  reseal(bad, rec[3]);
  EXPECT_NE(errorOf(bad).find("decompression failed"), std::string::npos) << errorOf(bad);
  bad = compact.bytes;
  std::uint32_t n;
  std::memcpy(&n, bad.data() + rec[3], 4);
  int refused = 0, flips = 0;
  for (std::size_t at = rec[3] + 4 + 12; at < rec[3] + 4 + n; at += 7, ++flips)
  {
    std::string d = compact.bytes;
    d[at] ^= 0x10;
    reseal(d, rec[3]);
    const std::string e = errorOf(d);
    EXPECT_NE(e.find("damaged record at byte " + std::to_string(rec[3])), std::string::npos) << "flip at " << at << ": " << e;
    refused += !e.empty();
  }
  EXPECT_EQ(refused, flips);
  // the header announcing one fragment less: a chunk past the count
  bad = compact.bytes;
  std::int64_t f;
  const std::size_t fAt = rec[0] + 4 + 4 + 4 + 8 + 8 + 8;
  std::memcpy(&f, bad.data() + fAt, 8);
  f -= 1;
  std::memcpy(&bad[fAt], &f, 8);
  reseal(bad, rec[0]);
  EXPECT_NE(errorOf(bad).find("header announces"), std::string::npos) << errorOf(bad);
  // unchanged bytes but a checksum off: the framing's message
  bad = compact.bytes;
  bad[rec[3] + 4 + n] ^= 0x01;
  EXPECT_NE(errorOf(bad).find("checksum mismatch"), std::string::npos);
}
} // namespace

TEST(ModelStreamCompact, RefinementRoundTripPrefixesDamage)
{
  const TetMesh g = grid(9);
  checkCompact(g, refinementHistory(g, 9, 0.05), 1.0);
}

TEST(ModelStreamCompact, DecimationRoundTripPrefixesDamage)
{
  const TetMesh g = grid(7);
  SimplifyOptions o;
  o.maxError = o.maxWarping = 0.0;
  o.historyError = o.historyWarping = 0.1;
  checkCompact(g, decimateEdgeCollapse(g.view(), o).history, -1.0);
}
