// TetViz kernel: what the two layouts of the model stream share (record
// framing, the reader's state) and the compact layout's entry points
// (ModelStreamCompact.cpp). Format: docs/MULTIRES_STREAM.md. Internal.
#pragma once
#include "tetviz/multires/ModelStream.h"

#include <array>
#include <cstdint>
#include <cstring>
#include <iosfwd>
#include <string>
#include <vector>

namespace tetviz
{
namespace modelstream
{

constexpr std::uint32_t kEnd = 0xFFFFFFFFu;
constexpr std::uint32_t kMaxRecord = 0x7FFFFFFFu;
constexpr std::uint32_t kVersionPlain = 2;   ///< records of one fragment, raw (1: no fingerprint)
constexpr std::uint32_t kVersionCompact = 3; ///< chunks of fragments, encoded and LZMA-compressed

/// One record of the stream, coarse to fine (record 0: the coarsest mesh),
/// in stream indices: what both layouts carry.
struct Record
{
  double accuracy = 0.0;
  std::vector<std::uint32_t> inputIds; ///< of the new vertices
  std::vector<double> points;          ///< 3 per new vertex
  std::vector<double> scalars;         ///< 1 per new vertex
  std::vector<std::uint32_t> removed;  ///< stream tet indices
  std::vector<std::array<std::uint32_t, 4>> created; ///< stream vertex indices
  void clear()
  {
    this->inputIds.clear();
    this->points.clear();
    this->scalars.clear();
    this->removed.clear();
    this->created.clear();
  }
};

/// A payload under construction (little-endian host, as every platform
/// TetViz builds on).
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
};

std::uint32_t fnv1a(const char* p, std::size_t n);
/// Writes length, payload, checksum; adds the bytes to `written`.
void emit(std::ostream& out, const std::string& payload, std::size_t& written);
[[noreturn]] void fail(std::size_t offset, const std::string& what);

/// Reads a payload's fields; throws (naming the record's offset) on overrun.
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
      modelstream::fail(this->offset, "record ends early");
    }
    T v;
    std::memcpy(&v, this->bytes.data() + this->at, sizeof(T));
    this->at += sizeof(T);
    return v;
  }
  [[noreturn]] void fail(const std::string& what) const { modelstream::fail(this->offset, what); }
};

/// What the reader has rebuilt so far; apply() checks a record against it
/// (ids in range, a tet removed once) and appends it.
struct ReaderState
{
  StreamedModel& s;
  std::vector<std::array<Id, 4>> tets; ///< stream order, stream vertex indices
  std::vector<Id> producer, consumer;  ///< per tet: record index - 1 (-1: coarsest) / -1
  std::vector<double> accuracy;        ///< after each record
  Id records = 0;                      ///< records applied
  explicit ReaderState(StreamedModel& m)
    : s(m)
  {
  }
  Id numberOfVertices() const { return static_cast<Id>(this->s.scalars.size()); }
  void apply(const Record& r, std::size_t offset);
};

/// Writes records in the compact layout: chunks of whole records, each
/// chunk's parts encoded (docs/MULTIRES_STREAM.md) and LZMA-compressed.
/// tets: every tet written so far (stream vertex indices), which the encoder
/// reads the removed tets' corners from.
class ChunkWriter
{
public:
  ChunkWriter(std::ostream& out, std::size_t& written, std::size_t chunkBytes);
  /// Adds record `index` (after the caller appended its created tets to
  /// `tets`); flushes the chunk when it reaches its budget (the coarsest mesh
  /// is a chunk alone).
  void add(const Record& r, const std::vector<std::array<std::uint32_t, 4>>& tets, std::uint32_t verticesAfter);
  void flush();
  std::int64_t explicitTets() const { return this->Explicit; }
  std::int64_t chunks() const { return this->Chunks; }

private:
  std::ostream& Out;
  std::size_t& Written;
  std::size_t Budget;
  std::size_t Raw = 0, RawTotal = 0;
  std::uint32_t First = 0, Count = 0;
  std::vector<std::string> P;
  std::int64_t Explicit = 0, Chunks = 0;
  std::int64_t PrevInputId = -1;
};

/// Decodes one chunk record (whole and checksum-verified) and applies its
/// records to `st`; throws tetviz::InputError naming `offset` when damaged.
void readChunk(const std::string& payload, std::size_t offset, ReaderState& st);

} // namespace modelstream
} // namespace tetviz
