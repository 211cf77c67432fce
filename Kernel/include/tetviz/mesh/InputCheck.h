// TetViz kernel: checks of the data entering the kernel (issue 16).
//
// Every array handed to the kernel from outside (a file, a VTK pipeline,
// Python) goes through these checks before any algorithm indexes with it:
// point ids in range, cell arrays well formed, coordinates and scalars finite,
// one scalar per point. Each check is one parallel pass over the array and
// throws tetviz::Error naming the first offending cell, point or array
// (the smallest index, whatever the thread count).
#pragma once

#include "tetviz/mesh/MeshView.h"

#include <cstdint>
#include <string>

namespace tetviz
{

/// The input is malformed (an id out of range, a NaN coordinate, an array of
/// the wrong size): thrown by the checks below. Its message starts with
/// "invalid input: " (kInputErrorPrefix), which survives every layer that
/// passes messages on as text (vtkErrorMacro, filters' own catch blocks):
/// the CLI exits with code 2 on it.
inline constexpr const char* kInputErrorPrefix = "invalid input: ";
class InputError : public Error
{
public:
  explicit InputError(const std::string& what)
    : Error(kInputErrorPrefix + what)
  {
  }
};

/// A cell array in VTK's layout: cell c holds connectivity[offsets[c] ..
/// offsets[c+1]). Checks offsets[0] == 0, offsets never decrease,
/// offsets[numberOfCells] == connectivitySize, and every id is in
/// [0, numberOfPoints). `what` names the cells in the message ("cell",
/// "polygon", ...). offsets holds numberOfCells + 1 values.
void checkCellArray(const std::int64_t* offsets, Id numberOfCells, const std::int64_t* connectivity,
  Id connectivitySize, Id numberOfPoints, const char* what = "cell");
void checkCellArray(const std::int32_t* offsets, Id numberOfCells, const std::int32_t* connectivity,
  Id connectivitySize, Id numberOfPoints, const char* what = "cell");

/// Every id of every tetrahedron in [0, numberOfPoints).
void checkTetIds(const TetsView& tets, Id numberOfPoints);

/// Coordinates are float32/float64, present when count > 0, and finite.
void checkFinitePoints(const PointsView& points);

/// Every value is finite ("NaN" or "infinite" and the point in the message).
void checkFiniteScalars(const ScalarView& scalars, const std::string& arrayName);

struct InputCheckOptions
{
  bool finiteScalars = true; // false: NaN scalars are allowed (validation reports them)
  bool tetIdsChecked = false; // true: the caller has checked the ids already (skips that pass)
  std::string scalarName;    // for messages
};

/// All of the above on a mesh view: finite points, tet ids in range, one
/// scalar per point (when there are scalars) and finite scalars.
void checkMeshInput(const MeshView& mesh, const InputCheckOptions& options = {});

} // namespace tetviz
