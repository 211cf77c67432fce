// TetViz VTK layer: what the volume renderers share (private header of
// TetViz::RenderingVolume, header-only):
//   toKernelCamera(vtkCamera*)            the camera in the kernel's terms
//   convertProperty(vtkVolumeProperty*)   vtkColorTransferFunction /
//                                         vtkPiecewiseFunction -> tetviz::TransferFunction
//   MeshCache / prepareMesh(...)          the input as a tetrahedral MeshView
//                                         (tetrahedralized with a notice when needed)
//   zbufferToDepth(...)                   window depth -> eye depth
#pragma once

#include "tvKernelBridgeInternal.h"
#include "tvTetrahedralize.h"

#include "tetviz/render/Camera.h"
#include "tetviz/render/TransferFunction.h"
#include "tetviz/render/VolumeRendering.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkDataSet.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkPointData.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include <array>
#include <cmath>
#include <utility>
#include <limits>
#include <string>
#include <vector>

namespace tvVolumeInternal
{

/// The kernel camera of a vtkCamera (position, focal point, view-up, view
/// angle, parallel projection and scale, clipping range). Window centre,
/// view shear, off-axis and stereo projections are not represented.
inline tetviz::Camera toKernelCamera(vtkCamera* c)
{
  tetviz::Camera k;
  double v[3];
  c->GetPosition(v);
  k.position = { v[0], v[1], v[2] };
  c->GetFocalPoint(v);
  k.focalPoint = { v[0], v[1], v[2] };
  c->GetViewUp(v);
  k.viewUp = { v[0], v[1], v[2] };
  k.viewAngle = c->GetViewAngle();
  k.parallelProjection = c->GetParallelProjection() != 0;
  k.parallelScale = c->GetParallelScale();
  double r[2];
  c->GetClippingRange(r);
  k.nearClip = r[0];
  k.farClip = r[1];
  return k;
}

/// The transfer function of one component of a vtkVolumeProperty.
struct PropertyConversion
{
  tetviz::TransferFunction tf;
  double unitDistance = 1.0;
  /// True when the kernel function is VTK's function itself: piecewise
  /// linear in RGB (every node with midpoint 0.5 and sharpness 0, RGB colour
  /// space, linear scale) or VTK's Step colour space (exact jumps). Otherwise
  /// the nonlinear segments are sampled (see sampleSegment) and `note` says so.
  bool exact = true;
  std::string note;
};

/// Dense samples per nonlinear segment, from which the kept nodes are chosen.
inline constexpr int kSamplesPerSegment = 1024;
/// Largest difference allowed between the piecewise-linear kernel function
/// and VTK's at the dense samples: a quarter of an 8-bit level (three
/// quarters for CIEDE2000, whose colours VTK itself rounds to 8 bits).
inline constexpr double kSampleTolerance = 0.2 / 255.0; // checked at 7 points per interval: 1/4 level between them
inline constexpr double kSampleToleranceCIEDE2000 = 0.75 / 255.0;

/// The nonlinear segment [x0, x1] of a VTK function given by dense samples
/// (x[k], v[k][0..nc-1]), k = 0..n-1 (x[0] = x0, x[n-1] = x1), reduced to the
/// fewest kept samples such that the polyline through them is within `tol` of
/// every sample (recursive split at the worst sample). Calls
/// keep(x, v) for each kept sample after the first, in order.
template <int NC, class Keep>
void simplifySegment(const std::vector<double>& x, const std::vector<std::array<double, NC>>& v, double tol, Keep&& keep)
{
  std::vector<std::pair<int, int>> stack{ { 0, static_cast<int>(x.size()) - 1 } };
  std::vector<int> kept;
  while (!stack.empty())
  {
    const auto [a, b] = stack.back();
    stack.pop_back();
    int worst = -1;
    double worstErr = tol;
    for (int k = a + 1; k < b; ++k)
    {
      const double t = (x[k] - x[a]) / (x[b] - x[a]);
      for (int c = 0; c < NC; ++c)
      {
        const double e = std::abs(v[k][c] - (v[a][c] + t * (v[b][c] - v[a][c])));
        if (e > worstErr)
        {
          worstErr = e;
          worst = k;
        }
      }
    }
    if (worst < 0)
    {
      kept.push_back(b);
    }
    else
    {
      stack.push_back({ worst, b }); // the left part is processed first
      stack.push_back({ a, worst });
    }
  }
  for (int k : kept)
  {
    keep(x[k], v[k]);
  }
}

/// The nonlinear segment (x0, x1] of a VTK function f (f(x, out[NC])) as
/// kept samples: each interval is split in two while the linear
/// interpolation of its ends is off f by more than `tol` at any of 7 interior
/// points (finer near kinks, e.g. at a midpoint with sharpness), down to
/// 2^-16 of the segment. Calls keep(x, v) for each sample after x0, in order.
template <int NC, class F, class Keep>
void bisectSegment(double x0, const std::array<double, NC>& v0, double x1, const std::array<double, NC>& v1, F&& f,
  double tol, Keep&& keep)
{
  struct Item
  {
    double xa, xb;
    std::array<double, NC> va, vb;
    int depth;
  };
  std::vector<Item> stack{ { x0, x1, v0, v1, 0 } };
  while (!stack.empty())
  {
    const Item it = stack.back();
    stack.pop_back();
    bool ok = true;
    if (it.depth < 16)
    {
      std::array<double, NC> v;
      for (int k = 1; k < 8 && ok; ++k)
      {
        const double t = k / 8.0;
        f(it.xa + t * (it.xb - it.xa), v.data());
        for (int c = 0; c < NC; ++c)
        {
          if (std::abs(v[c] - (it.va[c] + t * (it.vb[c] - it.va[c]))) > tol)
          {
            ok = false;
          }
        }
      }
    }
    if (ok)
    {
      keep(it.xb, it.vb);
      continue;
    }
    const double xm = 0.5 * (it.xa + it.xb);
    std::array<double, NC> vm;
    f(xm, vm.data());
    stack.push_back({ xm, it.xb, vm, it.vb, it.depth + 1 }); // the left half is processed first
    stack.push_back({ it.xa, xm, it.va, vm, it.depth + 1 });
  }
}

/// Dense abscissae of [x0, x1].
inline std::vector<double> denseSamples(double x0, double x1, int n)
{
  std::vector<double> x(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
  {
    x[k] = k == n - 1 ? x1 : x0 + (x1 - x0) * k / (n - 1);
  }
  return x;
}

/// A vtkPiecewiseFunction (opacity or gray) into the kernel's nodes.
template <class Add>
bool convertPiecewise(vtkPiecewiseFunction* f, Add&& add)
{
  auto linearNode = [](double mid, double sharp) { return mid == 0.5 && sharp == 0.0; };
  const int n = f->GetSize();
  bool exact = true;
  double node[4], next[4];
  for (int i = 0; i < n; ++i)
  {
    f->GetNodeValue(i, node);
    if (i == 0)
    {
      add(node[0], node[1]);
    }
    if (i + 1 >= n)
    {
      break;
    }
    f->GetNodeValue(i + 1, next);
    if (linearNode(node[2], node[3]))
    {
      add(next[0], next[1]);
      continue;
    }
    exact = false;
    bisectSegment<1>(
      node[0], { { node[1] } }, next[0], { { next[1] } }, [f](double x, double* v) { v[0] = f->GetValue(x); },
      kSampleTolerance, [&](double xs, const std::array<double, 1>& vs) { add(xs, vs[0]); });
  }
  return exact;
}

/// `model`: the optical model the kernel function reads the opacity with
/// (vtkVolumeProperty's documented rule by default).
inline PropertyConversion convertProperty(vtkVolumeProperty* p, int component = 0,
  tetviz::OpacityModel model = tetviz::OpacityModel::Accumulated)
{
  PropertyConversion out;
  out.tf.setOpacityModel(model);
  if (!p)
  {
    throw tetviz::Error("no vtkVolumeProperty");
  }
  out.unitDistance = p->GetScalarOpacityUnitDistance(component);
  vtkPiecewiseFunction* opacity = p->GetScalarOpacity(component);
  if (!opacity || opacity->GetSize() == 0)
  {
    throw tetviz::Error("the volume property's scalar opacity function has no node");
  }
  auto linearNode = [](double mid, double sharp) { return mid == 0.5 && sharp == 0.0; };

  // Opacity.
  out.exact = convertPiecewise(opacity, [&](double x, double a) { out.tf.addOpacity(x, a); }) && out.exact;
  out.tf.setOpacityClamping(opacity->GetClamping() != 0);

  // Colour: RGB or gray.
  if (p->GetColorChannels(component) == 1)
  {
    vtkPiecewiseFunction* gray = p->GetGrayTransferFunction(component);
    if (!gray || gray->GetSize() == 0)
    {
      throw tetviz::Error("the volume property's gray transfer function has no node");
    }
    out.exact = convertPiecewise(gray, [&](double x, double g) { out.tf.addColor(x, g, g, g); }) && out.exact;
    out.tf.setColorClamping(gray->GetClamping() != 0);
  }
  else
  {
    vtkColorTransferFunction* ctf = p->GetRGBTransferFunction(component);
    const int n = ctf ? ctf->GetSize() : 0;
    if (n == 0)
    {
      throw tetviz::Error("the volume property's colour transfer function has no node");
    }
    const int space = ctf->GetColorSpace();
    const bool logScale = ctf->GetScale() == VTK_CTF_LOG10;
    double node[6], next[6];
    if (space == VTK_CTF_STEP && !logScale)
    {
      // Step: on (x_i, x_{i+1}] the colour of node i+1 (VTK's convention),
      // at x_0 the colour of node 0: exact jumps one ulp after each node.
      for (int i = 0; i < n; ++i)
      {
        ctf->GetNodeValue(i, node);
        if (i > 0)
        {
          double prev[6];
          ctf->GetNodeValue(i - 1, prev);
          out.tf.addColor(std::nextafter(prev[0], HUGE_VAL), node[1], node[2], node[3]);
        }
        out.tf.addColor(node[0], node[1], node[2], node[3]);
      }
    }
    else
    {
      const bool ciede = space == VTK_CTF_LAB_CIEDE2000;
      for (int i = 0; i < n; ++i)
      {
        ctf->GetNodeValue(i, node);
        if (i == 0)
        {
          double c[3];
          ctf->GetColor(node[0], c); // VTK's own value at the node (CIEDE2000 rounds it)
          out.tf.addColor(node[0], c[0], c[1], c[2]);
        }
        if (i + 1 >= n)
        {
          break;
        }
        ctf->GetNodeValue(i + 1, next);
        if (space == VTK_CTF_RGB && !logScale && linearNode(node[4], node[5]))
        {
          out.tf.addColor(next[0], next[1], next[2], next[3]);
          continue;
        }
        out.exact = false;
        auto keep = [&](double xs, const std::array<double, 3>& c) { out.tf.addColor(xs, c[0], c[1], c[2]); };
        if (!ciede)
        {
          std::array<double, 3> c0, c1;
          ctf->GetColor(node[0], c0.data());
          ctf->GetColor(next[0], c1.data());
          bisectSegment<3>(node[0], c0, next[0], c1,
            [ctf](double x, double* v) { ctf->GetColor(x, v); }, kSampleTolerance, keep);
          continue;
        }
        // CIEDE2000 costs VTK a path search (~0.1 s) per call: one table per
        // segment, simplified. VTK's path leaves a node with a jump (its
        // colours are rounded to 8 bits along a discrete path): the value one
        // ulp after the node is kept as a jump.
        const std::vector<double> x = denseSamples(node[0], next[0], kSamplesPerSegment / 4);
        std::vector<std::array<double, 3>> v(x.size());
        std::vector<double> table(3 * x.size());
        ctf->GetTable(node[0], next[0], static_cast<int>(x.size()), table.data());
        for (std::size_t k = 0; k < x.size(); ++k)
        {
          v[k] = { table[3 * k], table[3 * k + 1], table[3 * k + 2] };
        }
        const double after = std::nextafter(node[0], HUGE_VAL);
        ctf->GetColor(after, v[0].data());
        out.tf.addColor(after, v[0][0], v[0][1], v[0][2]);
        std::vector<double> xs = x;
        xs[0] = after;
        simplifySegment<3>(xs, v, kSampleToleranceCIEDE2000, keep);
        if (i + 2 == n)
        {
          // ... and so does the clamped colour after the last node.
          double c[3];
          const double beyond = std::nextafter(next[0], HUGE_VAL);
          ctf->GetColor(beyond, c);
          out.tf.addColor(beyond, c[0], c[1], c[2]);
        }
      }
    }
    out.tf.setColorClamping(ctf->GetClamping() != 0);
    if (ctf->GetUseAboveRangeColor() || ctf->GetUseBelowRangeColor())
    {
      out.note += "above/below-range colours are ignored; ";
    }
  }
  if (!out.exact)
  {
    out.note += "a transfer function is not piecewise linear in RGB (midpoint/sharpness, colour space or "
                "log scale): its nonlinear segments are sampled to within a quarter of an 8-bit level";
  }
  out.tf.compile();
  return out;
}

/// The input seen as a tetrahedral complex, rebuilt when the input, its
/// scalars or the component change.
struct MeshCache
{
  vtkSmartPointer<vtkUnstructuredGrid> grid; // all VTK_TETRA
  tvKernelBridge::MeshBridge bridge;
  vtkDataSet* input = nullptr;
  vtkMTimeType inputTime = 0;
  vtkDataArray* scalars = nullptr;
  vtkMTimeType scalarsTime = 0;
  int component = 0;
  bool tetrahedralized = false;
  vtkIdType nonTetCells = 0;
  vtkMTimeType buildTime = 0; // incremented on every rebuild

  void clear()
  {
    this->grid = nullptr;
    this->bridge = tvKernelBridge::MeshBridge();
    this->input = nullptr;
    this->scalars = nullptr;
    this->inputTime = this->scalarsTime = 0;
  }
};

/// Makes `cache` a view of `input` (point scalars `scalars`, one component).
/// Returns true when rebuilt. Non-tetrahedral cells are tetrahedralized by
/// tvTetrahedralize when `tetrahedralize` is on (`notice` says so), else it is
/// an error. Throws tetviz::Error with a clear message on bad input.
inline bool prepareMesh(vtkDataSet* input, vtkDataArray* scalars, int component, bool tetrahedralize,
  MeshCache& cache, std::string& notice)
{
  notice.clear();
  if (!input)
  {
    throw tetviz::Error("no input");
  }
  if (cache.grid && cache.input == input && cache.inputTime == input->GetMTime() && cache.scalars == scalars &&
    scalars && cache.scalarsTime == scalars->GetMTime() && cache.component == component)
  {
    return false;
  }
  cache.clear();
  if (input->GetNumberOfCells() == 0 || input->GetNumberOfPoints() == 0)
  {
    throw tetviz::Error("the input has no cells to render");
  }
  if (!scalars)
  {
    throw tetviz::Error("the input has no point scalars to render (cell scalars are not supported: use "
                        "vtkCellDataToPointData)");
  }
  if (component < 0 || component >= scalars->GetNumberOfComponents())
  {
    throw tetviz::Error("scalar component " + std::to_string(component) + " out of range");
  }
  vtkSmartPointer<vtkUnstructuredGrid> grid = vtkUnstructuredGrid::SafeDownCast(input);
  vtkIdType nonTets = 0;
  if (grid)
  {
    vtkUnsignedCharArray* types = grid->GetCellTypesArray();
    for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
    {
      nonTets += types->GetValue(c) != VTK_TETRA;
    }
  }
  else
  {
    nonTets = input->GetNumberOfCells();
  }
  if (nonTets > 0)
  {
    if (!tetrahedralize)
    {
      throw tetviz::Error(std::to_string(nonTets) +
        " cell(s) are not tetrahedra: tetrahedralize the input (tvTetrahedralize) or turn "
        "TetrahedralizeNonTetCells on");
    }
    vtkNew<tvTetrahedralize> tet;
    tet->SetInputData(input);
    tet->Update();
    if (tet->GetErrorCode() != 0 || !tet->GetOutput() || tet->GetOutput()->GetNumberOfCells() == 0)
    {
      throw tetviz::Error("the input could not be tetrahedralized");
    }
    grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
    grid->ShallowCopy(tet->GetOutput());
    notice = std::to_string(nonTets) + " non-tetrahedral cell(s) tetrahedralized into " +
      std::to_string(grid->GetNumberOfCells()) + " tetrahedra";
    cache.tetrahedralized = true;
  }
  tvKernelBridge::makeMeshView(grid, scalars, component, cache.bridge);
  if (!cache.bridge.nonTetCells.empty())
  {
    throw tetviz::Error(tvKernelBridge::describeNonTetCells(grid, cache.bridge.nonTetCells));
  }
  cache.grid = grid;
  cache.input = input;
  cache.inputTime = input->GetMTime();
  cache.scalars = scalars;
  cache.scalarsTime = scalars->GetMTime();
  cache.component = component;
  cache.nonTetCells = nonTets;
  ++cache.buildTime;
  return true;
}

/// Eye depths (distance along the view direction, the kernel's ray
/// parameter) of window depth-buffer values in [0,1] for the camera's
/// projection; 1 (nothing drawn) becomes +inf.
inline void zbufferToDepth(const float* z, std::size_t n, const tetviz::Camera& cam, std::vector<float>& depth)
{
  depth.resize(n);
  const double zn = cam.nearClip, zf = cam.farClip;
  for (std::size_t k = 0; k < n; ++k)
  {
    const double w = z[k];
    if (!(w < 1.0))
    {
      depth[k] = std::numeric_limits<float>::infinity();
      continue;
    }
    double d;
    if (cam.parallelProjection)
    {
      d = zn + w * (zf - zn);
    }
    else
    {
      const double ndc = 2.0 * w - 1.0;
      d = 2.0 * zf * zn / ((zf + zn) - ndc * (zf - zn));
    }
    depth[k] = static_cast<float>(d);
  }
}

/// The kernel image as a vtkImageData (width x height x 1, spacing 1): point
/// arrays "RGBA" (float, premultiplied, active scalars), "RGBA8" (unsigned
/// char), "SegmentCount" (int) and, when given, "OrderViolation" (unsigned char).
inline void toImageData(const tetviz::VolumeImage& img, const std::vector<std::uint8_t>* violations, vtkImageData* out)
{
  out->Initialize();
  out->SetDimensions(img.width, img.height, 1);
  out->SetOrigin(0.0, 0.0, 0.0);
  out->SetSpacing(1.0, 1.0, 1.0);
  const vtkIdType n = static_cast<vtkIdType>(img.pixels());
  vtkNew<vtkFloatArray> rgba;
  rgba->SetName("RGBA");
  rgba->SetNumberOfComponents(4);
  rgba->SetNumberOfTuples(n);
  std::copy(img.rgba.begin(), img.rgba.end(), rgba->GetPointer(0));
  vtkNew<vtkUnsignedCharArray> rgba8;
  rgba8->SetName("RGBA8");
  rgba8->SetNumberOfComponents(4);
  rgba8->SetNumberOfTuples(n);
  const std::vector<std::uint8_t> q = img.toRGBA8();
  std::copy(q.begin(), q.end(), rgba8->GetPointer(0));
  vtkNew<vtkIntArray> segs;
  segs->SetName("SegmentCount");
  segs->SetNumberOfTuples(n);
  std::copy(img.segments.begin(), img.segments.end(), segs->GetPointer(0));
  vtkPointData* pd = out->GetPointData();
  pd->SetScalars(rgba);
  pd->AddArray(rgba8);
  pd->AddArray(segs);
  if (violations && violations->size() == img.pixels())
  {
    vtkNew<vtkUnsignedCharArray> v;
    v->SetName("OrderViolation");
    v->SetNumberOfTuples(n);
    std::copy(violations->begin(), violations->end(), v->GetPointer(0));
    pd->AddArray(v);
  }
}

/// The kernel image of a vtkImageData made by toImageData ("RGBA" array).
inline bool fromImageData(vtkImageData* in, tetviz::VolumeImage& img)
{
  int dims[3];
  in->GetDimensions(dims);
  vtkFloatArray* rgba = vtkFloatArray::SafeDownCast(in->GetPointData()->GetArray("RGBA"));
  if (!rgba || rgba->GetNumberOfComponents() != 4 || rgba->GetNumberOfTuples() != static_cast<vtkIdType>(dims[0]) * dims[1])
  {
    return false;
  }
  img.resize(dims[0], dims[1]);
  std::copy(rgba->GetPointer(0), rgba->GetPointer(0) + 4 * rgba->GetNumberOfTuples(), img.rgba.begin());
  if (vtkIntArray* segs = vtkIntArray::SafeDownCast(in->GetPointData()->GetArray("SegmentCount")))
  {
    std::copy(segs->GetPointer(0), segs->GetPointer(0) + segs->GetNumberOfTuples(), img.segments.begin());
  }
  return true;
}

} // namespace tvVolumeInternal
