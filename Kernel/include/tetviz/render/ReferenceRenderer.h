// TetViz kernel: the reference direct volume renderer of a tetrahedral
// complex (the ground truth the projected-tetrahedra renderer is measured
// against; thesis 2.3.2, ray tracing).
//
// For each pixel ray (Camera.h): every tetrahedron whose box the ray meets is
// found through a BVH over the tetrahedra's bounding boxes, and the exact
// interval of the ray inside it is computed from the four face half-spaces
// (in world coordinates). Zero-volume tetrahedra (exact orientation test)
// are skipped: they have no interior; duplicated points need nothing special
// (a tetrahedron with two coincident corners has zero volume); non-convex
// boundaries and several components are no special case either, since all
// crossed tetrahedra are found, not walked through adjacency. The intervals
// are clipped to [near, far] and to the opaque depth, sorted by depth, and
// each segment's emission-absorption integral (EmissionAbsorption.h) is
// computed by adaptive Gauss-Kronrod quadrature, the scalar at both ends
// interpolated with barycentric coordinates, the transfer function
// evaluated from its node lists.
//
// Accuracy: the quadrature target is `tolerance` (default 1e-6) on every
// colour channel of every pixel, split over the pixel's segments in
// proportion to their lengths; transmittance and alpha are exact to rounding.
// Slow by design. Multithreaded over rows (TBB); each pixel is computed by one
// thread with a fixed sequence of operations, so the image does not depend on
// the number of threads.
#pragma once

#include "tetviz/render/Bvh.h"
#include "tetviz/mesh/MeshView.h"
#include "tetviz/render/VolumeRendering.h"

#include <vector>

namespace tetviz
{

struct ReferenceRenderStats
{
  Id rays = 0;
  Id segments = 0;             // ray segments integrated (all pixels)
  int maxSegmentsPerPixel = 0;
  long long evaluations = 0;   // integrand evaluations of the quadrature
  double seconds = 0.0;
};

class ReferenceRenderer
{
public:
  /// Takes a view of the mesh (the memory must outlive the renderer's use)
  /// and builds the BVH. Throws tetviz::Error when the mesh has no scalars or
  /// bad indices.
  void setMesh(const MeshView& mesh, const Monitor& monitor = silentMonitor());
  /// Zero-volume tetrahedra of the mesh (skipped).
  Id numberOfDegenerateTets() const { return this->Degenerate; }

  void setTolerance(double t) { this->Tolerance = t; }
  double tolerance() const { return this->Tolerance; }

  /// Renders the image (see VolumeRendering.h for the conventions).
  VolumeImage render(const VolumeRenderSettings& settings, const Monitor& monitor = silentMonitor());
  const ReferenceRenderStats& lastStats() const { return this->Stats; }

private:
  MeshView Mesh;
  Bvh Tree;
  std::vector<signed char> Orientation; // exact sign of each tet's volume
  Id Degenerate = 0;
  double Tolerance = 1e-6;
  ReferenceRenderStats Stats;
};

} // namespace tetviz
