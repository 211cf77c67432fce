// tetviz_bench_multires: a size study of a denser encoding of a refinement
// model (issue 13's "model <= 3x the full mesh"), not a file format (yet).
//
// For a Delaunay refinement, every tet created at step s is the vertex p_s
// inserted at s joined to a boundary face of the cavity, and every such face
// is a face of one tet that step s removed. So with the tets ordered by their
// creation step, a created tet is (the local index i of a removed tet among
// the tets step s removes, in id order; its face j), two small numbers. The
// encoding: the initial tets (4 ids each), per step p_s and the number of tets
// it creates, per created tet (i, j) as one or two bytes (an escape and 4
// ids for a tet not of that form), per tet the step
// that destroys it as a delta to the one that created it, the points and the
// scalars; each part LZMA-compressed (vtkLZMADataCompressor, one buffer per
// part). The study decodes the tets back and checks them against the model.
#pragma once
#include <string>

class vtkUnstructuredGrid;

namespace multiresbench
{
struct EncodingStudy
{
  bool applicable = false; ///< every step's created tets share a vertex and are made of faces of its removed tets
  std::string reason;      ///< why not applicable
  long long explicitTets = 0; ///< created tets not of that form, stored as 4 ids
  long long emptySteps = 0;   ///< steps that create no tet
  bool decodes = false;    ///< the decoded tets equal the model's
  long long bytes = 0;     ///< total compressed bytes of every part
  long long tetBytes = 0, destroyBytes = 0, stepBytes = 0, pointBytes = 0, scalarBytes = 0, accuracyBytes = 0;
  long long connectivityBytes = 0; ///< the model's connectivity as 32-bit ids, LZMA, for comparison
};

EncodingStudy studyEncoding(vtkUnstructuredGrid* model);
} // namespace multiresbench
