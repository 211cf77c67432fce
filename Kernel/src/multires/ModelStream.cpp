// TetViz kernel: the progressive model stream (tetviz/multires/ModelStream.h,
// format in docs/MULTIRES_STREAM.md).
#include "tetviz/multires/ModelStream.h"

#include "tetviz/mesh/InputCheck.h"

#include <cstdint>
#include <cstring>
#include <istream>
#include <limits>
#include <ostream>
#include <sstream>

namespace tetviz
{

namespace
{
constexpr char kMagic[8] = { 'T', 'V', 'M', 'R', 'S', 'T', 'R', '1' };
constexpr std::uint32_t kVersion = 2; // 2: the data fingerprint after the scalar name (1: none)
constexpr std::uint32_t kEnd = 0xFFFFFFFFu;
constexpr std::uint32_t kMaxRecord = 0x7FFFFFFFu;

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

/// A record's payload under construction (little-endian host assumed, as
/// every platform TetViz builds on).
struct Payload
{
  std::string bytes;
  template <class T>
  void put(T v)
  {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    this->bytes.append(b, sizeof(T));
  }
  void putVertex(Id inputId, const std::array<double, 3>& p, double s)
  {
    this->put<std::uint32_t>(static_cast<std::uint32_t>(inputId));
    this->put(p[0]);
    this->put(p[1]);
    this->put(p[2]);
    this->put(s);
  }
};

/// Writes length, payload, checksum.
void emit(std::ostream& out, const Payload& p, std::size_t& written)
{
  if (p.bytes.size() > kMaxRecord)
  {
    throw Error("multires stream: a record of " + std::to_string(p.bytes.size()) + " bytes is too large");
  }
  const std::uint32_t n = static_cast<std::uint32_t>(p.bytes.size());
  const std::uint32_t sum = fnv1a(p.bytes.data(), p.bytes.size());
  out.write(reinterpret_cast<const char*>(&n), 4);
  out.write(p.bytes.data(), static_cast<std::streamsize>(n));
  out.write(reinterpret_cast<const char*>(&sum), 4);
  written += 8 + n;
}

/// Reads a payload's fields; throws on overrun (a damaged record whose
/// checksum happened to match cannot be read past its end).
struct Cursor
{
  const std::string& bytes;
  std::size_t at = 0;
  std::size_t offset; // of the record in the file, for messages
  template <class T>
  T get()
  {
    if (this->at + sizeof(T) > this->bytes.size())
    {
      fail("record ends early");
    }
    T v;
    std::memcpy(&v, this->bytes.data() + this->at, sizeof(T));
    this->at += sizeof(T);
    return v;
  }
  [[noreturn]] void fail(const std::string& what) const
  {
    std::ostringstream e;
    e << "multires stream: damaged record at byte " << this->offset << ": " << what;
    throw InputError(e.str());
  }
};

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
  const Id* inputIds)
{
  const Id np = points.size();
  const Id nt = tets.size();
  const Id nf = dag.numberOfFragments();
  if (np > static_cast<Id>(kEnd) || nt > static_cast<Id>(kEnd))
  {
    throw Error("multires stream: more than 2^32 points or tets");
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
  std::int64_t vertices = 0;
  std::vector<std::int64_t> tetIndex(static_cast<std::size_t>(nt), -1);
  std::int64_t streamed = 0;
  std::size_t written = 0;

  out.write(kMagic, 8);
  written += 8;
  Payload header;
  header.put(kVersion);
  header.put<std::uint32_t>(info.refinement ? 0u : 1u);
  header.put(info.scalarRange);
  header.put(info.diagonal);
  header.put<std::int64_t>(info.numberOfInputPoints);
  header.put<std::int64_t>(nf);
  header.put<std::uint32_t>(static_cast<std::uint32_t>(info.scalarName.size()));
  header.bytes.append(info.scalarName);
  header.put<std::uint32_t>(static_cast<std::uint32_t>(info.dataFingerprint.size()));
  header.bytes.append(info.dataFingerprint);
  emit(out, header, written);

  // Adds the vertices of tet t not yet streamed, then t's corners.
  auto addTet = [&](Id t, Payload& verts, std::uint32_t& newVerts, Payload& corners) {
    const Id* v = tets[t];
    for (int k = 0; k < 4; ++k)
    {
      if (v[k] < 0 || v[k] >= np)
      {
        throw Error("multires stream: tet " + std::to_string(t) + " has a point id out of range");
      }
      if (vertexIndex[v[k]] < 0)
      {
        vertexIndex[v[k]] = vertices++;
        verts.putVertex(inputIds ? inputIds[v[k]] : v[k], points[v[k]], scalars[v[k]]);
        ++newVerts;
      }
      corners.put<std::uint32_t>(static_cast<std::uint32_t>(vertexIndex[v[k]]));
    }
    tetIndex[t] = streamed++;
  };
  auto record = [&](Id fragment, const Id* removed, Id nRemoved, const Id* created, Id nCreated) {
    Payload verts, corners, p;
    std::uint32_t newVerts = 0;
    for (Id i = 0; i < nCreated; ++i)
    {
      addTet(created[i], verts, newVerts, corners);
    }
    p.put(accuracy(fragment + 1));
    p.put(newVerts);
    p.bytes += verts.bytes;
    p.put<std::uint32_t>(static_cast<std::uint32_t>(nRemoved));
    for (Id i = 0; i < nRemoved; ++i)
    {
      if (tetIndex[removed[i]] < 0)
      {
        throw Error("multires stream: a fragment removes a tet not streamed yet (the DAG is not in history order)");
      }
      p.put<std::uint32_t>(static_cast<std::uint32_t>(tetIndex[removed[i]]));
    }
    p.put<std::uint32_t>(static_cast<std::uint32_t>(nCreated));
    p.bytes += corners.bytes;
    emit(out, p, written);
  };
  // the coarsest mesh: fragment "-1", removing nothing
  record(-1, nullptr, 0, dag.roots.data(), static_cast<Id>(dag.roots.size()));
  for (Id f = 0; f < nf; ++f)
  {
    record(f, dag.lower.data() + dag.lowerStart[f], dag.lowerStart[f + 1] - dag.lowerStart[f],
      dag.upper.data() + dag.upperStart[f], dag.upperStart[f + 1] - dag.upperStart[f]);
  }
  out.write(reinterpret_cast<const char*>(&kEnd), 4);
  written += 4;
  out.flush();
  if (!out)
  {
    throw Error("multires stream: write failed");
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
    if (version != 1 && version != kVersion)
    {
      throw InputError("multires stream: version " + std::to_string(version) + " (this reader knows " +
        std::to_string(kVersion) + ")");
    }
    const std::uint32_t flags = c.get<std::uint32_t>();
    s.info.refinement = (flags & 1u) == 0;
    s.info.scalarRange = c.get<double>();
    s.info.diagonal = c.get<double>();
    s.info.numberOfInputPoints = c.get<std::int64_t>();
    s.fragmentsInFile = c.get<std::int64_t>();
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
  std::vector<std::array<Id, 4>> tets;
  std::vector<Id> producer, consumer; // per tet: record index (-1 base) / -1
  std::vector<double> accuracy;       // after each record (0: the coarsest mesh)
  Id records = 0;
  for (;; ++records)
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
      if (records == 0)
      {
        throw InputError("multires stream: the file ends before its coarsest mesh is whole");
      }
      break;
    }
    Cursor c{ payload, 0, offset };
    const double acc = c.get<double>();
    if (!(acc >= 0.0))
    {
      c.fail("accuracy " + std::to_string(acc));
    }
    const std::uint32_t nv = c.get<std::uint32_t>();
    for (std::uint32_t i = 0; i < nv; ++i)
    {
      s.inputIds.push_back(c.get<std::uint32_t>());
      for (int k = 0; k < 3; ++k)
      {
        s.points.push_back(c.get<double>());
      }
      s.scalars.push_back(c.get<double>());
    }
    const std::uint32_t nr = c.get<std::uint32_t>();
    if (records == 0 && nr != 0)
    {
      c.fail("the coarsest mesh removes tets");
    }
    const Id fragment = records - 1;
    for (std::uint32_t i = 0; i < nr; ++i)
    {
      const std::int64_t t = c.get<std::uint32_t>();
      if (t < 0 || t >= static_cast<std::int64_t>(tets.size()) || consumer[t] != -1)
      {
        c.fail("removes tet " + std::to_string(t) + ", which is not in the mesh");
      }
      consumer[t] = fragment;
    }
    const std::uint32_t nc = c.get<std::uint32_t>();
    const std::int64_t nverts = static_cast<std::int64_t>(s.scalars.size());
    for (std::uint32_t i = 0; i < nc; ++i)
    {
      std::array<Id, 4> t;
      for (int k = 0; k < 4; ++k)
      {
        const std::int64_t v = c.get<std::uint32_t>();
        if (v < 0 || v >= nverts)
        {
          c.fail("vertex " + std::to_string(v) + " out of range");
        }
        t[k] = v;
      }
      tets.push_back(t);
      producer.push_back(fragment);
      consumer.push_back(-1);
    }
    if (c.at != payload.size())
    {
      c.fail("trailing bytes");
    }
    accuracy.push_back(acc);
    offset += 8 + payload.size();
  }
  s.bytesRead = offset;
  s.fragmentsRead = records - 1;
  if (s.complete && s.fragmentsRead != s.fragmentsInFile)
  {
    throw InputError("multires stream: " + std::to_string(s.fragmentsRead) + " fragments, the header announces " +
      std::to_string(s.fragmentsInFile));
  }

  // The history of the prefix in the original direction.
  const Id nf = s.fragmentsRead;
  const Id nt = static_cast<Id>(tets.size());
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
    stepAccuracy[i] = s.info.refinement ? accuracy[i] : accuracy[nf - i];
  }
  const History h = historyOfModel(tets, createdBy.data(), destroyedBy.data(), stepAccuracy, s.info.refinement,
    s.info.scalarRange, s.info.diagonal);
  s.model = buildHistoricalModel(h);
  // a decimation prefix starts from a mesh that is not the exact one
  s.model.stepAccuracy[0] = stepAccuracy[0];
  return s;
}

} // namespace tetviz
