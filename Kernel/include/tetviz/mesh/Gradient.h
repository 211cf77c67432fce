// TetViz kernel: per-vertex gradients of the piecewise-linear field.
//
// Thesis section 2.2.2: "Gradients of the scalar field at the vertices of the
// mesh can be computed in a preprocessing step, as the weighted average of
// normalized gradients on all tetrahedra sharing the vertex v, where the
// weight for the contribution of a tetrahedron t is given by the solid angle
// of t at v." The isosurface normals interpolate these along the cut edges.
#pragma once

#include "tetviz/mesh/MeshView.h"

#include <vector>

namespace tetviz
{

struct GradientOptions
{
  /// Normalize each tet's gradient before averaging (the thesis's form, which
  /// gives directions only). Off by default: the weighted average of the raw
  /// gradients is exact for linear fields.
  bool normalizeTetGradients = false;
};

/// 3 doubles per point. Degenerate tetrahedra contribute nothing; points in
/// no tetrahedron get a zero gradient. Multithreaded.
std::vector<double> vertexGradients(const MeshView& mesh, const GradientOptions& options = {},
  const Monitor& m = silentMonitor());

} // namespace tetviz
