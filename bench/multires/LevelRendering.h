// tetviz_bench_multires: one level rendered by each mapper, timed the same
// way for every row (the bench's transfer function and camera), and the
// clock and median the bench's figures share.
#pragma once
#include <vtkSmartPointer.h>

#include <vector>

class vtkCamera;
class vtkUnstructuredGrid;
class vtkVolumeProperty;

namespace multiresbench
{
/// Seconds on a steady clock.
double now();
/// The median (0 for none).
double median(std::vector<double> v);

/// The bench's transfer function over the scalar range r: a colour ramp and
/// opacity peaks, unit distance diag / 40.
vtkSmartPointer<vtkVolumeProperty> makeProperty(const double r[2], double diag);
/// The bench's view of bounds b (azimuth 30, elevation 20, zoom 1.2).
void frameCamera(vtkCamera* cam, const double b[6]);

/// Figures of tvProjectedTetrahedraMapper's last timed frame.
struct TetVizFrame
{
  long long fragments = 0; // pixel fragments (the per-pixel work)
  double sortSeconds = 0;
  double tileSeconds = 0;  // the renderer's tiles (per-fragment work)
  /// The tiles' wall time per fragment, in ns (0 without fragments).
  double nsPerFragment() const { return this->fragments > 0 ? 1e9 * this->tileSeconds / this->fragments : 0.0; }
};

/// Seconds of one tvProjectedTetrahedraMapper frame (RenderToImage, MPVO, no
/// background lifting, every frame projected): the median of `repeat` frames
/// after a first one (its sort structure built; its time in `first` unless
/// null).
double renderTetViz(vtkUnstructuredGrid* g, vtkVolumeProperty* p, vtkCamera* cam, int size, int repeat,
  double* first, TetVizFrame* figures = nullptr);
/// Median seconds of `repeat` vtkProjectedTetrahedraMapper frames (its
/// default vtkCellCenterDepthSort) in an offscreen window, after a first one.
double renderVtk(vtkUnstructuredGrid* g, vtkVolumeProperty* p, vtkCamera* cam, int size, int repeat);
} // namespace multiresbench
