// TetViz kernel: the compact layout of the model stream (header version 3,
// docs/MULTIRES_STREAM.md): records grouped in chunks; per chunk ten parts,
// each encoded densely and compressed on its own with LZMA (liblzma, the .xz
// container at preset 5 with a CRC32, as VTK's vtkLZMADataCompressor at the
// XML writers' default level), so the kernel reads and writes the format
// without VTK.
//
// The encoding of a created tet: a refinement step inserts a vertex p and
// fills its cavity with p joined to the cavity's boundary faces, each a face
// of a tet the step removed; an undone edge collapse re-creates the tets of
// the split vertex b, each a removed tet with b in the place of one corner.
// So per record an apex vertex (common to every created tet), and per created
// tet: (local index i of a removed tet, corner j it replaces) and the
// permutation of the result's corners into the tet's stored order: a varint
// and a byte, mostly zero. A tet not of that form is an escape and 4 ids.
#include "ModelStreamInternal.h"

#include <lzma.h>

#include <algorithm>
#include <ostream>

namespace tetviz
{
namespace modelstream
{
namespace
{
enum Part
{
  Accuracy, ///< f64 per record (byte-shuffled)
  Counts,   ///< per record: varints new vertices, removed, created
  InputIds, ///< per new vertex: zigzag varint of id - previous id - 1 (previous: -1 at the chunk's start)
  Points,   ///< 3 f64 per new vertex (byte-shuffled)
  Scalars,  ///< f64 per new vertex (byte-shuffled)
  Removed,  ///< per record, descending: varint tetsBefore - 1 - r0, then r(k-1) - r(k) - 1
  Apex,     ///< per record: varint 0 (none) or verticesAfter - apex
  Codes,    ///< per created tet: varint 0 (explicit) or 1 + 4 i + j
  Perms,    ///< per coded tet: byte, the permutation (0..23) of the candidate's corners
  ExplicitIds, ///< per explicit tet: 4 varints verticesAfter - 1 - v
  NumberOfParts
};
constexpr int kPreset = 5;
constexpr std::size_t kMinChunk = 4096;
constexpr std::size_t kMaxPart = std::size_t(1) << 30;

/// The 24 orders of 4 corners, lexicographic: tet[k] = candidate[perm[k]].
struct PermTable
{
  std::array<std::array<int, 4>, 24> p;
  PermTable()
  {
    std::array<int, 4> a = { 0, 1, 2, 3 };
    for (int i = 0; i < 24; ++i)
    {
      this->p[i] = a;
      std::next_permutation(a.begin(), a.end());
    }
  }
};
const PermTable& perms()
{
  static const PermTable p;
  return p;
}

void putVarint(std::string& s, std::uint64_t v)
{
  while (v >= 0x80)
  {
    s.push_back(static_cast<char>((v & 0x7f) | 0x80));
    v >>= 7;
  }
  s.push_back(static_cast<char>(v));
}
void putDouble(std::string& s, double v)
{
  char b[8];
  std::memcpy(b, &v, 8);
  s.append(b, 8);
}

/// Byte planes of 8-byte values: byte k of every value, k = 0..7.
std::string shuffle8(const std::string& in)
{
  const std::size_t n = in.size() / 8;
  std::string out(in.size(), '\0');
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < 8; ++k)
      out[k * n + i] = in[8 * i + k];
  return out;
}
std::string unshuffle8(const std::string& in)
{
  const std::size_t n = in.size() / 8;
  std::string out(in.size(), '\0');
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < 8; ++k)
      out[8 * i + k] = in[k * n + i];
  return out;
}
bool shuffled(int part)
{
  return part == Accuracy || part == Points || part == Scalars;
}

std::string compress(const std::string& raw)
{
  if (raw.empty())
  {
    return std::string();
  }
  // The preset's LZMA1 options with the dictionary cut to the part's size
  // (a power of two, at least liblzma's 4 KiB): a dictionary larger than the
  // input finds no more matches, but the encoder allocates and clears match
  // finder tables after it (preset 5: 94 MiB for every part, most of a
  // small chunk's time) and the decoder a buffer of the dictionary's size.
  lzma_options_lzma options;
  if (lzma_lzma_preset(&options, kPreset))
  {
    throw Error("multires stream: LZMA preset " + std::to_string(kPreset) + " is not supported by liblzma");
  }
  std::uint32_t dict = LZMA_DICT_SIZE_MIN;
  while (dict < raw.size() && dict < options.dict_size)
  {
    dict *= 2;
  }
  options.dict_size = std::min(dict, options.dict_size);
  const lzma_filter filters[] = { { LZMA_FILTER_LZMA2, &options }, { LZMA_VLI_UNKNOWN, nullptr } };
  std::string out(lzma_stream_buffer_bound(raw.size()), '\0');
  std::size_t pos = 0;
  const lzma_ret r = lzma_stream_buffer_encode(const_cast<lzma_filter*>(filters), LZMA_CHECK_CRC32, nullptr,
    reinterpret_cast<const std::uint8_t*>(raw.data()), raw.size(), reinterpret_cast<std::uint8_t*>(&out[0]), &pos,
    out.size());
  if (r != LZMA_OK)
  {
    throw Error("multires stream: LZMA compression failed (code " + std::to_string(static_cast<int>(r)) + ")");
  }
  out.resize(pos);
  return out;
}

const char* lzmaName(lzma_ret r)
{
  switch (r)
  {
    case LZMA_DATA_ERROR: return "corrupt data";
    case LZMA_FORMAT_ERROR: return "not an .xz stream";
    case LZMA_OPTIONS_ERROR: return "unsupported options";
    case LZMA_MEMLIMIT_ERROR: return "over the memory limit";
    case LZMA_MEM_ERROR: return "out of memory";
    case LZMA_BUF_ERROR: return "data ends early or holds more than announced";
    case LZMA_OK: return "data ends early";
    default: return "error";
  }
}

/// Decompresses exactly `rawSize` bytes (the output grows as it decodes, so
/// a damaged size allocates no more than the data really holds).
std::string decompress(const char* data, std::size_t n, std::size_t rawSize, std::size_t offset, int part)
{
  const std::string where = "part " + std::to_string(part) + ": ";
  if (rawSize == 0 || n == 0)
  {
    if (rawSize != 0 || n != 0)
    {
      fail(offset, where + "empty compressed data for " + std::to_string(rawSize) + " bytes");
    }
    return std::string();
  }
  lzma_stream z = LZMA_STREAM_INIT;
  if (lzma_stream_decoder(&z, std::uint64_t(1) << 28, 0) != LZMA_OK)
  {
    throw Error("multires stream: cannot start the LZMA decoder");
  }
  std::string out(std::min(rawSize, std::max<std::size_t>(4 * n, 65536)), '\0');
  z.next_in = reinterpret_cast<const std::uint8_t*>(data);
  z.avail_in = n;
  std::size_t pos = 0;
  lzma_ret r = LZMA_OK;
  for (;;)
  {
    z.next_out = reinterpret_cast<std::uint8_t*>(&out[0]) + pos;
    z.avail_out = out.size() - pos;
    r = lzma_code(&z, LZMA_FINISH);
    pos = out.size() - z.avail_out;
    if (r != LZMA_OK)
    {
      break;
    }
    if (z.avail_out == 0)
    {
      if (out.size() == rawSize)
      {
        r = LZMA_BUF_ERROR; // more data than announced
        break;
      }
      out.resize(std::min(rawSize, 2 * out.size()));
    }
    else if (z.avail_in == 0)
    {
      r = LZMA_BUF_ERROR; // the compressed data ends early
      break;
    }
  }
  const std::size_t left = z.avail_in;
  lzma_end(&z);
  if (r != LZMA_STREAM_END || left != 0 || pos != rawSize)
  {
    fail(offset, where + "decompression failed (liblzma: " +
        (r == LZMA_STREAM_END ? std::string("not exactly the announced data") : std::string(lzmaName(r))) + ", " +
        std::to_string(pos) + " of " + std::to_string(rawSize) + " bytes)");
  }
  return out;
}

/// Reads one decoded part.
struct PartReader
{
  std::string bytes;
  std::size_t at = 0;
  std::size_t offset = 0;
  int part = 0;
  [[noreturn]] void bad(const std::string& what) const
  {
    fail(this->offset, "part " + std::to_string(this->part) + ": " + what);
  }
  std::uint64_t varint()
  {
    std::uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7)
    {
      if (this->at >= this->bytes.size())
      {
        this->bad("ends early");
      }
      const auto b = static_cast<unsigned char>(this->bytes[this->at++]);
      v |= static_cast<std::uint64_t>(b & 0x7f) << shift;
      if (!(b & 0x80))
      {
        return v;
      }
    }
    this->bad("a number of more than 64 bits");
  }
  std::uint32_t u32(std::uint64_t limit)
  {
    const std::uint64_t v = this->varint();
    if (v > limit)
    {
      this->bad("value " + std::to_string(v) + " out of range");
    }
    return static_cast<std::uint32_t>(v);
  }
  double f64()
  {
    if (this->at + 8 > this->bytes.size())
    {
      this->bad("ends early");
    }
    double v;
    std::memcpy(&v, this->bytes.data() + this->at, 8);
    this->at += 8;
    return v;
  }
  unsigned byte()
  {
    if (this->at >= this->bytes.size())
    {
      this->bad("ends early");
    }
    return static_cast<unsigned char>(this->bytes[this->at++]);
  }
};

std::array<std::uint32_t, 3> sortedFace(const std::array<std::uint32_t, 4>& t, int j)
{
  std::array<std::uint32_t, 3> f;
  int k = 0;
  for (int m = 0; m < 4; ++m)
    if (m != j)
      f[k++] = t[m];
  std::sort(f.begin(), f.end());
  return f;
}
} // namespace

ChunkWriter::ChunkWriter(std::ostream& out, std::size_t& written, std::size_t chunkBytes)
  : Out(out)
  , Written(written)
  , Budget(std::max(chunkBytes, kMinChunk))
  , P(NumberOfParts)
{
}

void ChunkWriter::add(const Record& r, const std::vector<std::array<std::uint32_t, 4>>& tets, std::uint32_t verticesAfter)
{
  if (this->Count == 0)
  {
    this->PrevInputId = -1;
  }
  putDouble(this->P[Accuracy], r.accuracy);
  putVarint(this->P[Counts], r.scalars.size());
  putVarint(this->P[Counts], r.removed.size());
  putVarint(this->P[Counts], r.created.size());
  for (std::size_t i = 0; i < r.scalars.size(); ++i)
  {
    const std::int64_t d = static_cast<std::int64_t>(r.inputIds[i]) - this->PrevInputId - 1;
    putVarint(this->P[InputIds], (static_cast<std::uint64_t>(d) << 1) ^ static_cast<std::uint64_t>(d >> 63));
    this->PrevInputId = r.inputIds[i];
    for (int k = 0; k < 3; ++k)
      putDouble(this->P[Points], r.points[3 * i + k]);
    putDouble(this->P[Scalars], r.scalars[i]);
  }
  // removed tets, descending (the order the codes' local indices refer to)
  std::vector<std::uint32_t> removed = r.removed;
  std::sort(removed.begin(), removed.end(), std::greater<std::uint32_t>());
  const std::uint64_t before = tets.size() - r.created.size();
  for (std::size_t i = 0; i < removed.size(); ++i)
    putVarint(this->P[Removed], i == 0 ? before - 1 - removed[0] : std::uint64_t(removed[i - 1]) - removed[i] - 1);
  // the apex: the newest vertex common to every created tet
  std::int64_t apex = -1;
  if (!r.created.empty() && !removed.empty())
  {
    for (const std::uint32_t v : r.created[0])
    {
      bool all = true;
      for (const auto& c : r.created)
        all = all && std::find(c.begin(), c.end(), v) != c.end();
      if (all && static_cast<std::int64_t>(v) > apex)
        apex = v;
    }
  }
  putVarint(this->P[Apex], apex < 0 ? 0 : std::uint64_t(verticesAfter) - static_cast<std::uint64_t>(apex));
  // faces of the removed tets: (sorted corners) -> 4 i + j
  std::vector<std::pair<std::array<std::uint32_t, 3>, std::uint32_t>> faces;
  if (apex >= 0)
  {
    faces.reserve(4 * removed.size());
    for (std::size_t i = 0; i < removed.size(); ++i)
      for (int j = 0; j < 4; ++j)
        faces.emplace_back(sortedFace(tets[removed[i]], j), static_cast<std::uint32_t>(4 * i + j));
    std::sort(faces.begin(), faces.end());
  }
  for (const auto& c : r.created)
  {
    bool coded = false;
    if (apex >= 0)
    {
      const int at = static_cast<int>(std::find(c.begin(), c.end(), static_cast<std::uint32_t>(apex)) - c.begin());
      const std::array<std::uint32_t, 3> f = sortedFace(c, at);
      auto it = std::lower_bound(faces.begin(), faces.end(), std::make_pair(f, std::uint32_t(0)));
      if (it != faces.end() && it->first == f)
      {
        const std::uint32_t q = it->second;
        std::array<std::uint32_t, 4> cand = tets[removed[q / 4]];
        cand[q % 4] = static_cast<std::uint32_t>(apex);
        for (int p = 0; p < 24 && !coded; ++p)
        {
          const auto& o = perms().p[p];
          if (c[0] == cand[o[0]] && c[1] == cand[o[1]] && c[2] == cand[o[2]] && c[3] == cand[o[3]])
          {
            putVarint(this->P[Codes], 1 + std::uint64_t(q));
            this->P[Perms].push_back(static_cast<char>(p));
            coded = true;
          }
        }
      }
    }
    if (!coded)
    {
      putVarint(this->P[Codes], 0);
      for (const std::uint32_t v : c)
        putVarint(this->P[ExplicitIds], std::uint64_t(verticesAfter) - 1 - v);
      ++this->Explicit;
    }
  }
  ++this->Count;
  std::size_t raw = 0;
  for (const auto& p : this->P)
    raw += p.size();
  this->Raw = raw;
  // the coarsest mesh alone; then chunks growing with the stream
  const std::size_t budget = std::min(this->Budget, std::max(kMinChunk, this->RawTotal / 4));
  if (this->First == 0 || this->Raw >= budget)
  {
    this->flush();
  }
}

void ChunkWriter::flush()
{
  if (this->Count == 0)
  {
    return;
  }
  Payload c;
  c.put<std::uint32_t>(this->First);
  c.put<std::uint32_t>(this->Count);
  c.put<std::uint32_t>(NumberOfParts);
  for (int i = 0; i < NumberOfParts; ++i)
  {
    const std::string z = compress(shuffled(i) ? shuffle8(this->P[i]) : this->P[i]);
    c.put<std::uint32_t>(static_cast<std::uint32_t>(this->P[i].size()));
    c.put<std::uint32_t>(static_cast<std::uint32_t>(z.size()));
    c.bytes += z;
    this->P[i].clear();
  }
  emit(this->Out, c.bytes, this->Written);
  this->RawTotal += this->Raw;
  this->Raw = 0;
  this->First += this->Count;
  this->Count = 0;
  ++this->Chunks;
}

void readChunk(const std::string& payload, std::size_t offset, ReaderState& st)
{
  Cursor c{ payload, 0, offset };
  const std::uint32_t first = c.get<std::uint32_t>();
  const std::uint32_t count = c.get<std::uint32_t>();
  const std::uint32_t nparts = c.get<std::uint32_t>();
  if (first != st.records)
  {
    c.fail("the chunk starts at record " + std::to_string(first) + ", expected " + std::to_string(st.records));
  }
  if (count == 0 || static_cast<std::int64_t>(first) + count - 1 > st.s.fragmentsInFile)
  {
    c.fail("a chunk of " + std::to_string(count) + " records from record " + std::to_string(first) + " (the header announces " +
      std::to_string(st.s.fragmentsInFile) + " fragments)");
  }
  if (nparts != NumberOfParts)
  {
    c.fail(std::to_string(nparts) + " parts (expected " + std::to_string(NumberOfParts) + ")");
  }
  std::vector<PartReader> part(NumberOfParts);
  for (int i = 0; i < NumberOfParts; ++i)
  {
    const std::uint32_t raw = c.get<std::uint32_t>();
    const std::uint32_t z = c.get<std::uint32_t>();
    if (raw > kMaxPart || z > payload.size() - c.at)
    {
      c.fail("part " + std::to_string(i) + " of " + std::to_string(z) + " bytes (" + std::to_string(raw) +
        " raw) does not fit the chunk");
    }
    if (shuffled(i) && raw % 8 != 0)
    {
      c.fail("part " + std::to_string(i) + ": " + std::to_string(raw) + " bytes, not a multiple of 8");
    }
    part[i].bytes = decompress(payload.data() + c.at, z, raw, offset, i);
    if (shuffled(i))
      part[i].bytes = unshuffle8(part[i].bytes);
    part[i].offset = offset;
    part[i].part = i;
    c.at += z;
  }
  if (c.at != payload.size())
  {
    c.fail("trailing bytes");
  }
  Record r;
  std::int64_t prevId = -1;
  for (std::uint32_t k = 0; k < count; ++k)
  {
    r.clear();
    r.accuracy = part[Accuracy].f64();
    const std::uint32_t nv = part[Counts].u32(kEnd);
    const std::uint32_t nr = part[Counts].u32(kEnd);
    const std::uint32_t nc = part[Counts].u32(kEnd);
    for (std::uint32_t i = 0; i < nv; ++i)
    {
      const std::uint64_t zz = part[InputIds].varint();
      const std::int64_t d = static_cast<std::int64_t>(zz >> 1) ^ -static_cast<std::int64_t>(zz & 1);
      const std::int64_t id = prevId + 1 + d;
      if (id < 0 || id > static_cast<std::int64_t>(kEnd))
      {
        part[InputIds].bad("input point id " + std::to_string(id) + " out of range");
      }
      r.inputIds.push_back(static_cast<std::uint32_t>(id));
      prevId = id;
      for (int m = 0; m < 3; ++m)
        r.points.push_back(part[Points].f64());
      r.scalars.push_back(part[Scalars].f64());
    }
    const std::uint64_t before = st.tets.size();
    for (std::uint32_t i = 0; i < nr; ++i)
    {
      const std::uint64_t d = part[Removed].varint();
      const std::uint64_t prev = i == 0 ? before : r.removed.back();
      if (d >= prev)
      {
        part[Removed].bad("removes a tet that is not in the mesh");
      }
      r.removed.push_back(static_cast<std::uint32_t>(prev - 1 - d));
    }
    const std::uint64_t verticesAfter = static_cast<std::uint64_t>(st.numberOfVertices()) + nv;
    const std::uint64_t a = part[Apex].varint();
    if (a > verticesAfter)
    {
      part[Apex].bad("apex out of range");
    }
    const std::int64_t apex = a == 0 ? -1 : static_cast<std::int64_t>(verticesAfter - a);
    for (std::uint32_t i = 0; i < nc; ++i)
    {
      const std::uint64_t code = part[Codes].varint();
      std::array<std::uint32_t, 4> t;
      if (code == 0)
      {
        for (int m = 0; m < 4; ++m)
        {
          const std::uint64_t v = part[ExplicitIds].varint();
          if (v >= verticesAfter)
          {
            part[ExplicitIds].bad("vertex out of range");
          }
          t[m] = static_cast<std::uint32_t>(verticesAfter - 1 - v);
        }
      }
      else
      {
        const std::uint64_t q = code - 1;
        if (apex < 0 || q / 4 >= nr)
        {
          part[Codes].bad("code " + std::to_string(code) + " for a record of " + std::to_string(nr) +
            " removed tets" + (apex < 0 ? " and no apex" : ""));
        }
        const unsigned p = part[Perms].byte();
        if (p >= 24)
        {
          part[Perms].bad("permutation " + std::to_string(p));
        }
        const std::array<Id, 4>& rem = st.tets[r.removed[q / 4]];
        std::array<std::uint32_t, 4> cand;
        for (int m = 0; m < 4; ++m)
          cand[m] = static_cast<std::uint32_t>(rem[m]);
        cand[q % 4] = static_cast<std::uint32_t>(apex);
        const auto& o = perms().p[p];
        for (int m = 0; m < 4; ++m)
          t[m] = cand[o[m]];
      }
      r.created.push_back(t);
    }
    st.apply(r, offset);
  }
  for (const PartReader& p : part)
  {
    if (p.at != p.bytes.size())
    {
      p.bad("trailing bytes");
    }
  }
}

} // namespace modelstream
} // namespace tetviz
