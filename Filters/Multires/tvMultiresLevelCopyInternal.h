// TetViz VTK layer, private: the copy of an extracted level into its
// vtkUnstructuredGrid (tvMultiresExtract), with output arrays kept between
// executions.
//
// Moving a slider re-executes the extraction with a level of about the same
// size; fresh arrays for every execution cost their allocation and the page
// faults of first touch (a few MB at full resolution) and a parallel gather
// of a few thousand tuples costs more in thread wake-ups than it saves on a
// loaded machine. So:
//  - every output array is taken from a pool: the array of the previous
//    execution when nothing but the pool holds it any more (the output was
//    re-initialized and no consumer kept a reference: a consumer that keeps
//    the level, e.g. by ShallowCopy, keeps its arrays and gets new ones the
//    next time), else a new one; a reused array keeps its memory (VTK does
//    not shrink on SetNumberOfTuples) and is marked Modified once filled;
//  - the offsets of the tet cells (4 i) are written only past what a reused
//    offsets array already holds;
//  - tuples are gathered by fixed-size copies, serially below
//    kParallelTuples tuples (vtkSMPTools above).
#pragma once

#include "tvKernelBridgeInternal.h"

#include <vtkSmartPointer.h>

#include <map>
#include <string>

class vtkAbstractArray;
class vtkCellArray;
class vtkDataSetAttributes;

namespace tvMultiresLevel
{
using tetviz::Id;

/// Gathers serially below this many tuples.
constexpr vtkIdType kParallelTuples = vtkIdType(1) << 20;

class OutputArrays
{
public:
  /// An array of the class, type and components of `like`, named as it,
  /// with n tuples (contents undefined): the pooled one of `slot` when only
  /// the pool holds it, else a new one (then pooled). `kept` (optional):
  /// true when it is the pooled array with its memory (and values) kept.
  vtkAbstractArray* array(const std::string& slot, vtkAbstractArray* like, vtkIdType n, bool* kept = nullptr);
  /// n tets: a vtkCellArray in 64-bit storage whose offsets are set;
  /// `connectivity` receives its 4 n ids to fill.
  vtkSmartPointer<vtkCellArray> tets(vtkIdType n, Id*& connectivity);
  /// `out` := the arrays of `in` gathered through ids (tuple t = in's tuple
  /// ids[t]), active attributes kept; pooled under `prefix` + array index.
  void gatherAttributes(vtkDataSetAttributes* in, vtkDataSetAttributes* out, const Id* ids, vtkIdType n,
    const std::string& prefix);
  /// A vtkIdTypeArray `name` holding the n values (pooled under `name`).
  vtkAbstractArray* idArray(const char* name, const Id* values, vtkIdType n);
  void clear();
  /// How many arrays the last executions reused / made (for the tests).
  int reused() const { return this->Reused; }
  int made() const { return this->Made; }

private:
  std::map<std::string, vtkSmartPointer<vtkAbstractArray>> Pool;
  vtkIdType OffsetsFilled = 0; // the pooled offsets array's first values that hold 4 i
  int Reused = 0, Made = 0;
};

/// dst's tuple t := src's tuple ids[t], t < n (dst of src's class, type and
/// components, at least n tuples); marks dst Modified.
void gatherTuples(vtkAbstractArray* src, vtkAbstractArray* dst, const Id* ids, vtkIdType n);

} // namespace tvMultiresLevel
