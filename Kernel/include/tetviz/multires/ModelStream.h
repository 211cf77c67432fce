// TetViz kernel: progressive transmission of a historical model (thesis 6.2):
// a vertex stream ordered coarse to fine (format: docs/MULTIRES_STREAM.md).
//
// The stream holds the coarsest mesh, then the fragments of the model's DAG
// (tetviz/multires/SelectiveRefinement.h) in coarse-to-fine order, each with
// the vertices it introduces, the tets it removes (by their order in the
// stream) and the tets it creates, and the measured accuracy of the mesh
// after it. Every record carries a checksum. Any prefix of the stream ending
// after the coarsest mesh is a valid coarser model: its history is the
// fragments read so far (readModelStream rebuilds the model from them).
#pragma once
#include "tetviz/Core.h"
#include "tetviz/mesh/MeshView.h"
#include "tetviz/multires/HistoricalModel.h"
#include "tetviz/multires/SelectiveRefinement.h"

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace tetviz
{

struct ModelStreamInfo
{
  bool refinement = true; ///< the method the model was built by
  double scalarRange = 0.0;
  double diagonal = 0.0;
  Id numberOfInputPoints = 0; ///< of the dataset the model was built from
  std::string scalarName;
  /// The data the model was built from (tvMultiresBuild's tvDataFingerprint;
  /// empty: unknown, as in a version-1 stream).
  std::string dataFingerprint;
};

/// What writeModelStream reports of a write.
struct ModelStreamStats
{
  std::size_t bytes = 0;
  Id records = 0;      ///< the coarsest mesh and the fragments
  Id chunks = 0;       ///< compact layout: chunk records (plain: = records)
  Id codedTets = 0;    ///< compact layout: created tets stored as (removed tet, face, permutation)
  Id explicitTets = 0; ///< compact layout: created tets stored as 4 vertex indices
};

struct ModelStreamOptions
{
  /// The compact layout (header version 3: records grouped in chunks, each
  /// chunk's parts encoded densely and LZMA-compressed); false: the plain
  /// layout (version 2, one raw record per fragment).
  bool compact = false;
  /// Compact layout: the largest chunk's raw (uncompressed) bytes; chunks
  /// grow from 4 KiB to this (a chunk holds whole records, at least one).
  std::size_t chunkBytes = std::size_t(1) << 20;
  ModelStreamStats* stats = nullptr; ///< filled when given
};

/// Writes the model (points, their scalars, its tets over point ids, the DAG
/// of buildFragmentDag and the model's stepAccuracy) as a stream. inputIds:
/// the input point id of each model point (nullptr: the point's own id).
/// Returns the bytes written; throws tetviz::Error on a write failure or
/// inconsistent arguments.
std::size_t writeModelStream(std::ostream& out, const PointsView& points, const ScalarView& scalars,
  const TetsView& tets, const FragmentDag& dag, const std::vector<double>& stepAccuracy, const ModelStreamInfo& info,
  const Id* inputIds = nullptr, const ModelStreamOptions& options = ModelStreamOptions());

struct StreamedModel
{
  ModelStreamInfo info;
  /// The vertices read, in stream order (3 coordinates each), their scalar
  /// and their input point id.
  std::vector<double> points;
  std::vector<double> scalars;
  std::vector<Id> inputIds;
  /// The model of the prefix read (tets over stream vertex indices, in
  /// stream order), in the direction of the original method.
  HistoricalModel model;
  Id fragmentsRead = 0;
  Id fragmentsInFile = 0; ///< as the header announces
  bool complete = false;  ///< the end marker was read
  std::uint32_t version = 0; ///< of the header: 1, 2 (plain) or 3 (compact)
  std::size_t bytesRead = 0; ///< the valid prefix's length
};

/// Reads a stream: the header and the coarsest mesh must be whole and intact
/// (else tetviz::Error); then fragments up to the end marker (complete) or
/// the end of the data (a truncated file: the valid prefix, complete =
/// false). A record that is whole but damaged (checksum, ids out of range,
/// a tet removed twice) throws tetviz::Error naming its byte offset. Reads
/// both layouts; a compact stream's prefix is the model up to its last whole
/// chunk.
StreamedModel readModelStream(std::istream& in);

} // namespace tetviz
