// TetViz kernel: the pixel fragments a projected-tetrahedra renderer would
// draw for a mesh in a given view, from the geometry alone (no rasterization),
// for the frame budget (tetviz/multires/FrameBudget.h): the view of the next
// frame changes the fragments of a level of detail as much as its tet count
// does (around a turntable of Blunt Fin the fragments of one level range over
// 2.6x), so the budget asks what the candidate level costs in that view.
//
// A tetrahedron projects to a convex polygon (its silhouette) covered exactly
// once by its front faces and once by its back faces, so its area is half the
// sum of the absolute areas of its four projected faces. In pixels, that area
// is the expected number of pixel centres it covers: the fragments. The sum
// over the tets is the estimate. Tets with a vertex on or behind the eye plane
// (clip w <= 0) count 0; a tet across the image's border counts the part of
// its faces inside the image.
#pragma once
#include "tetviz/Core.h"
#include "tetviz/mesh/MeshView.h"

namespace tetviz
{

/// A view: the 4x4 matrix from world to clip coordinates (row-major, column
/// vectors: clip = M (x, y, z, 1); normalized device x, y = clip x, y / clip w
/// in [-1, 1], as vtkCamera::GetCompositeProjectionTransformMatrix(aspect, -1,
/// 1) gives it) and the image size in pixels.
struct ViewProjection
{
  double matrix[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
  int width = 0, height = 0;
};

/// The estimated fragments of `tets` over `points` in `view` (see above).
/// Ids must be in range (the caller's mesh is validated); throws tetviz::Error
/// on a view without pixels.
double estimateFragments(const PointsView& points, const TetsView& tets, const ViewProjection& view);

} // namespace tetviz
