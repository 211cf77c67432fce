// TetViz kernel: the progressive model stream (tetviz/multires/ModelStream.h,
// format in docs/MULTIRES_STREAM.md).
#include "tetviz/multires/ModelStream.h"

#include "ModelStreamInternal.h"

#include "tetviz/mesh/InputCheck.h"

#include <cstdint>
#include <cstring>
#include <istream>
#include <limits>
#include <ostream>
#include <sstream>

namespace tetviz
{

namespace modelstream
{
std::uint32_t fnv1a(const char* p, std::size_t n)
{
  std::uint32_t h = 2166136261u;
  for (std::size_t i = 0; i < n; ++i)
  {
    h ^= static_cast<unsigned char>(p[i]);
    h *= 16777619u;
  }
  return h;
}

void emit(std::ostream& out, const std::string& p, std::size_t& written)
{
  if (p.size() > kMaxRecord)
  {
    throw Error("multires stream: a record of " + std::to_string(p.size()) + " bytes is too large");
  }
  const std::uint32_t n = static_cast<std::uint32_t>(p.size());
  const std::uint32_t sum = fnv1a(p.data(), p.size());
  out.write(reinterpret_cast<const char*>(&n), 4);
  out.write(p.data(), static_cast<std::streamsize>(n));
  out.write(reinterpret_cast<const char*>(&sum), 4);
  written += 8 + n;
}

void fail(std::size_t offset, const std::string& what)
{
  std::ostringstream e;
  e << "multires stream: damaged record at byte " << offset << ": " << what;
  throw InputError(e.str());
}

void ReaderState::apply(const Record& r, std::size_t offset)
{
  if (!(r.accuracy >= 0.0))
  {
    fail(offset, "accuracy " + std::to_string(r.accuracy));
  }
  if (this->records > 0 && this->records > this->s.fragmentsInFile)
  {
    fail(offset, "more fragments than the header announces (" + std::to_string(this->s.fragmentsInFile) + ")");
  }
  if (this->records == 0 && !r.removed.empty())
  {
    fail(offset, "the coarsest mesh removes tets");
  }
  this->s.inputIds.insert(this->s.inputIds.end(), r.inputIds.begin(), r.inputIds.end());
  this->s.points.insert(this->s.points.end(), r.points.begin(), r.points.end());
  this->s.scalars.insert(this->s.scalars.end(), r.scalars.begin(), r.scalars.end());
  const Id fragment = this->records - 1;
  for (const std::uint32_t t : r.removed)
  {
    if (t >= this->tets.size() || this->consumer[t] != -1)
    {
      fail(offset, "removes tet " + std::to_string(t) + ", which is not in the mesh");
    }
    this->consumer[t] = fragment;
  }
  const std::int64_t nverts = this->numberOfVertices();
  for (const auto& c : r.created)
  {
    std::array<Id, 4> t;
    for (int k = 0; k < 4; ++k)
    {
      if (static_cast<std::int64_t>(c[k]) >= nverts)
      {
        fail(offset, "vertex " + std::to_string(c[k]) + " out of range");
      }
      t[k] = c[k];
    }
    this->tets.push_back(t);
    this->producer.push_back(fragment);
    this->consumer.push_back(-1);
  }
  this->accuracy.push_back(r.accuracy);
  ++this->records;
}
} // namespace modelstream

namespace
{
using namespace modelstream;
constexpr char kMagic[8] = { 'T', 'V', 'M', 'R', 'S', 'T', 'R', '1' };

/// The plain layout's record payload.
std::string plainPayload(const Record& r)
{
  Payload p;
  p.put(r.accuracy);
  p.put(static_cast<std::uint32_t>(r.scalars.size()));
  for (std::size_t i = 0; i < r.scalars.size(); ++i)
  {
    p.put(r.inputIds[i]);
    p.put(r.points[3 * i]);
    p.put(r.points[3 * i + 1]);
    p.put(r.points[3 * i + 2]);
    p.put(r.scalars[i]);
  }
  p.put(static_cast<std::uint32_t>(r.removed.size()));
  for (const std::uint32_t t : r.removed)
  {
    p.put(t);
  }
  p.put(static_cast<std::uint32_t>(r.created.size()));
  for (const auto& c : r.created)
  {
    for (const std::uint32_t v : c)
    {
      p.put(v);
    }
  }
  return p.bytes;
}

/// Parses a plain record (its counts bounded by the payload's length).
void parsePlain(const std::string& payload, std::size_t offset, Record& r)
{
  r.clear();
  Cursor c{ payload, 0, offset };
  r.accuracy = c.get<double>();
  const std::uint32_t nv = c.get<std::uint32_t>();
  if (nv > payload.size() / 36)
  {
    c.fail("record ends early");
  }
  for (std::uint32_t i = 0; i < nv; ++i)
  {
    r.inputIds.push_back(c.get<std::uint32_t>());
    for (int k = 0; k < 3; ++k)
    {
      r.points.push_back(c.get<double>());
    }
    r.scalars.push_back(c.get<double>());
  }
  const std::uint32_t nr = c.get<std::uint32_t>();
  if (nr > payload.size() / 4)
  {
    c.fail("record ends early");
  }
  for (std::uint32_t i = 0; i < nr; ++i)
  {
    r.removed.push_back(c.get<std::uint32_t>());
  }
  const std::uint32_t nc = c.get<std::uint32_t>();
  if (nc > payload.size() / 16)
  {
    c.fail("record ends early");
  }
  for (std::uint32_t i = 0; i < nc; ++i)
  {
    std::array<std::uint32_t, 4> t;
    for (int k = 0; k < 4; ++k)
    {
      t[k] = c.get<std::uint32_t>();
    }
    r.created.push_back(t);
  }
  if (c.at != payload.size())
  {
    c.fail("trailing bytes");
  }
}

enum class ReadStatus
{
  Ok,
  End,      // the end marker
  Truncated // the data end inside the record (or before it)
};

/// Reads one record at the stream's position (byte `offset` of a stream of
/// `size` bytes) into `payload`.
ReadStatus readRecord(std::istream& in, std::string& payload, std::size_t offset, std::size_t size)
{
  std::uint32_t n = 0;
  in.read(reinterpret_cast<char*>(&n), 4);
  if (in.gcount() != 4)
  {
    return ReadStatus::Truncated;
  }
  if (n == kEnd)
  {
    return ReadStatus::End;
  }
  if (n > kMaxRecord)
  {
    std::ostringstream e;
    e << "multires stream: damaged record at byte " << offset << ": length " << n;
    throw InputError(e.str());
  }
  if (offset + 8 + static_cast<std::size_t>(n) > size)
  {
    return ReadStatus::Truncated; // or a damaged length: the data end first either way
  }
  payload.resize(n);
  in.read(&payload[0], static_cast<std::streamsize>(n));
  if (static_cast<std::uint32_t>(in.gcount()) != n)
  {
    return ReadStatus::Truncated;
  }
  std::uint32_t sum = 0;
  in.read(reinterpret_cast<char*>(&sum), 4);
  if (in.gcount() != 4)
  {
    return ReadStatus::Truncated;
  }
  if (sum != fnv1a(payload.data(), payload.size()))
  {
    std::ostringstream e;
    e << "multires stream: damaged record at byte " << offset << " (checksum mismatch)";
    throw InputError(e.str());
  }
  return ReadStatus::Ok;
}
} // namespace

std::size_t writeModelStream(std::ostream& out, const PointsView& points, const ScalarView& scalars,
  const TetsView& tets, const FragmentDag& dag, const std::vector<double>& stepAccuracy, const ModelStreamInfo& info,
  const Id* inputIds, const ModelStreamOptions& options)
{
  const Id np = points.size();
  const Id nt = tets.size();
  const Id nf = dag.numberOfFragments();
  if (np > static_cast<Id>(kEnd) - 1 || nt > static_cast<Id>(kEnd) - 1)
  {
    throw Error("multires stream: more than 2^32 - 2 points or tets");
  }
  if (inputIds)
  {
    for (Id i = 0; i < np; ++i)
    {
      if (inputIds[i] < 0 || inputIds[i] > static_cast<Id>(kEnd))
      {
        throw Error("multires stream: input point id " + std::to_string(inputIds[i]) + " out of range");
      }
    }
  }
  if (scalars.size() != np || dag.numberOfTets != nt || static_cast<Id>(stepAccuracy.size()) != nf + 1 ||
    dag.refinement != info.refinement)
  {
    throw Error("multires stream: points, scalars, tets, DAG and step accuracies do not match");
  }
  // accuracy of the mesh after i fragments (coarse to fine)
  auto accuracy = [&](Id i) { return info.refinement ? stepAccuracy[i] : stepAccuracy[nf - i]; };
  std::vector<std::int64_t> vertexIndex(static_cast<std::size_t>(np), -1);
  std::uint32_t vertices = 0;
  std::vector<std::int64_t> tetIndex(static_cast<std::size_t>(nt), -1);
  std::vector<std::array<std::uint32_t, 4>> streamTets; // compact layout: what the codes refer to
  std::uint32_t streamed = 0;
  std::size_t written = 0;
  ModelStreamStats stats;

  out.write(kMagic, 8);
  written += 8;
  Payload header;
  header.put(options.compact ? kVersionCompact : kVersionPlain);
  header.put<std::uint32_t>(info.refinement ? 0u : 1u);
  header.put(info.scalarRange);
  header.put(info.diagonal);
  header.put<std::int64_t>(info.numberOfInputPoints);
  header.put<std::int64_t>(nf);
  header.put<std::uint32_t>(static_cast<std::uint32_t>(info.scalarName.size()));
  header.bytes.append(info.scalarName);
  header.put<std::uint32_t>(static_cast<std::uint32_t>(info.dataFingerprint.size()));
  header.bytes.append(info.dataFingerprint);
  emit(out, header.bytes, written);

  ChunkWriter chunks(out, written, options.chunkBytes);
  Record rec;
  auto record = [&](Id fragment, const Id* removed, Id nRemoved, const Id* created, Id nCreated) {
    rec.clear();
    rec.accuracy = accuracy(fragment + 1);
    for (Id i = 0; i < nRemoved; ++i)
    {
      if (tetIndex[removed[i]] < 0)
      {
        throw Error("multires stream: a fragment removes a tet not streamed yet (the DAG is not in history order)");
      }
      rec.removed.push_back(static_cast<std::uint32_t>(tetIndex[removed[i]]));
    }
    // the vertices of each created tet not yet streamed, then its corners
    for (Id i = 0; i < nCreated; ++i)
    {
      const Id t = created[i];
      const Id* v = tets[t];
      std::array<std::uint32_t, 4> c;
      for (int k = 0; k < 4; ++k)
      {
        if (v[k] < 0 || v[k] >= np)
        {
          throw Error("multires stream: tet " + std::to_string(t) + " has a point id out of range");
        }
        if (vertexIndex[v[k]] < 0)
        {
          vertexIndex[v[k]] = vertices++;
          rec.inputIds.push_back(static_cast<std::uint32_t>(inputIds ? inputIds[v[k]] : v[k]));
          const std::array<double, 3> p = points[v[k]];
          rec.points.insert(rec.points.end(), p.begin(), p.end());
          rec.scalars.push_back(scalars[v[k]]);
        }
        c[k] = static_cast<std::uint32_t>(vertexIndex[v[k]]);
      }
      rec.created.push_back(c);
      tetIndex[t] = streamed++;
    }
    ++stats.records;
    if (options.compact)
    {
      streamTets.insert(streamTets.end(), rec.created.begin(), rec.created.end());
      chunks.add(rec, streamTets, vertices);
    }
    else
    {
      emit(out, plainPayload(rec), written);
      ++stats.chunks;
    }
  };
  // the coarsest mesh: fragment "-1", removing nothing
  record(-1, nullptr, 0, dag.roots.data(), static_cast<Id>(dag.roots.size()));
  for (Id f = 0; f < nf; ++f)
  {
    record(f, dag.lower.data() + dag.lowerStart[f], dag.lowerStart[f + 1] - dag.lowerStart[f],
      dag.upper.data() + dag.upperStart[f], dag.upperStart[f + 1] - dag.upperStart[f]);
  }
  if (options.compact)
  {
    chunks.flush();
    stats.chunks = chunks.chunks();
    stats.explicitTets = chunks.explicitTets();
    stats.codedTets = static_cast<Id>(streamed) - stats.explicitTets;
  }
  out.write(reinterpret_cast<const char*>(&kEnd), 4);
  written += 4;
  out.flush();
  if (!out)
  {
    throw Error("multires stream: write failed");
  }
  stats.bytes = written;
  if (options.stats)
  {
    *options.stats = stats;
  }
  return written;
}

StreamedModel readModelStream(std::istream& in)
{
  StreamedModel s;
  std::string payload;
  const std::streampos start = in.tellg();
  in.seekg(0, std::ios::end);
  const std::streampos end = in.tellg();
  in.seekg(start);
  if (start < 0 || end < start || !in)
  {
    throw InputError("multires stream: the input is not seekable");
  }
  const std::size_t size = static_cast<std::size_t>(end - start);
  char magic[8] = { 0 };
  in.read(magic, 8);
  if (in.gcount() != 8 || std::memcmp(magic, kMagic, 8) != 0)
  {
    throw InputError("multires stream: not a TetViz model stream (no magic number)");
  }
  std::size_t offset = 8;
  if (readRecord(in, payload, offset, size) != ReadStatus::Ok)
  {
    throw InputError("multires stream: the file ends inside its header");
  }
  {
    Cursor c{ payload, 0, offset };
    const std::uint32_t version = c.get<std::uint32_t>();
    if (version < 1 || version > kVersionCompact)
    {
      throw InputError("multires stream: version " + std::to_string(version) + " (this reader knows 1 to " +
        std::to_string(kVersionCompact) + ")");
    }
    s.version = version;
    const std::uint32_t flags = c.get<std::uint32_t>();
    s.info.refinement = (flags & 1u) == 0;
    s.info.scalarRange = c.get<double>();
    s.info.diagonal = c.get<double>();
    s.info.numberOfInputPoints = c.get<std::int64_t>();
    s.fragmentsInFile = c.get<std::int64_t>();
    if (s.fragmentsInFile < 0)
    {
      c.fail("fragment count " + std::to_string(s.fragmentsInFile));
    }
    const std::uint32_t len = c.get<std::uint32_t>();
    if (c.at + len > payload.size())
    {
      c.fail("scalar name runs past the header");
    }
    s.info.scalarName = payload.substr(c.at, len);
    c.at += len;
    if (version >= 2)
    {
      const std::uint32_t flen = c.get<std::uint32_t>();
      if (c.at + flen > payload.size())
      {
        c.fail("data fingerprint runs past the header");
      }
      s.info.dataFingerprint = payload.substr(c.at, flen);
    }
  }
  offset += 8 + payload.size();

  // coarse-to-fine records: tets in stream order, per record the tets it
  // removes / creates
  ReaderState st(s);
  Record rec;
  for (;;)
  {
    const ReadStatus status = readRecord(in, payload, offset, size);
    if (status == ReadStatus::End)
    {
      s.complete = true;
      offset += 4;
      break;
    }
    if (status == ReadStatus::Truncated)
    {
      if (st.records == 0)
      {
        throw InputError("multires stream: the file ends before its coarsest mesh is whole");
      }
      break;
    }
    if (s.version == kVersionCompact)
    {
      readChunk(payload, offset, st);
    }
    else
    {
      parsePlain(payload, offset, rec);
      st.apply(rec, offset);
    }
    offset += 8 + payload.size();
  }
  if (st.records == 0)
  {
    throw InputError("multires stream: no coarsest mesh");
  }
  s.bytesRead = offset;
  s.fragmentsRead = st.records - 1;
  if (s.complete && s.fragmentsRead != s.fragmentsInFile)
  {
    throw InputError("multires stream: " + std::to_string(s.fragmentsRead) + " fragments, the header announces " +
      std::to_string(s.fragmentsInFile));
  }

  // The history of the prefix in the original direction.
  const Id nf = s.fragmentsRead;
  const Id nt = static_cast<Id>(st.tets.size());
  const std::vector<Id>& producer = st.producer;
  const std::vector<Id>& consumer = st.consumer;
  std::vector<Id> createdBy(static_cast<std::size_t>(nt)), destroyedBy(static_cast<std::size_t>(nt));
  std::vector<double> stepAccuracy(static_cast<std::size_t>(nf + 1));
  for (Id t = 0; t < nt; ++t)
  {
    if (s.info.refinement)
    {
      createdBy[t] = producer[t];
      destroyedBy[t] = consumer[t];
    }
    else // decimation step j undoes fragment nf-1-j
    {
      createdBy[t] = consumer[t] < 0 ? -1 : nf - 1 - consumer[t];
      destroyedBy[t] = producer[t] < 0 ? -1 : nf - 1 - producer[t];
    }
  }
  for (Id i = 0; i <= nf; ++i)
  {
    stepAccuracy[i] = s.info.refinement ? st.accuracy[i] : st.accuracy[nf - i];
  }
  const History h = historyOfModel(st.tets, createdBy.data(), destroyedBy.data(), stepAccuracy, s.info.refinement,
    s.info.scalarRange, s.info.diagonal);
  s.model = buildHistoricalModel(h);
  // a decimation prefix starts from a mesh that is not the exact one
  s.model.stepAccuracy[0] = stepAccuracy[0];
  return s;
}

} // namespace tetviz
