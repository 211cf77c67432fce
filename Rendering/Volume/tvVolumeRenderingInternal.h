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

#include <cmath>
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
  /// True when the VTK functions are piecewise linear in RGB (every node
  /// with midpoint 0.5 and sharpness 0, RGB colour space, no discretization):
  /// the kernel function is then the same function. Otherwise the nonlinear
  /// segments are sampled (kSamplesPerSegment per segment) and `note` says so.
  bool exact = true;
  std::string note;
};

inline constexpr int kSamplesPerSegment = 64;

inline PropertyConversion convertProperty(vtkVolumeProperty* p, int component = 0)
{
  PropertyConversion out;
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
  {
    const int n = opacity->GetSize();
    double node[4], next[4];
    for (int i = 0; i < n; ++i)
    {
      opacity->GetNodeValue(i, node);
      out.tf.addOpacity(node[0], node[1]);
      if (i + 1 < n && !linearNode(node[2], node[3]))
      {
        opacity->GetNodeValue(i + 1, next);
        for (int k = 1; k < kSamplesPerSegment; ++k)
        {
          const double x = node[0] + (next[0] - node[0]) * k / kSamplesPerSegment;
          out.tf.addOpacity(x, opacity->GetValue(x));
        }
        out.exact = false;
      }
    }
    out.tf.setOpacityClamping(opacity->GetClamping() != 0);
  }

  // Colour: RGB or gray.
  if (p->GetColorChannels(component) == 1)
  {
    vtkPiecewiseFunction* gray = p->GetGrayTransferFunction(component);
    const int n = gray ? gray->GetSize() : 0;
    if (n == 0)
    {
      throw tetviz::Error("the volume property's gray transfer function has no node");
    }
    double node[4], next[4];
    for (int i = 0; i < n; ++i)
    {
      gray->GetNodeValue(i, node);
      out.tf.addColor(node[0], node[1], node[1], node[1]);
      if (i + 1 < n && !linearNode(node[2], node[3]))
      {
        gray->GetNodeValue(i + 1, next);
        for (int k = 1; k < kSamplesPerSegment; ++k)
        {
          const double x = node[0] + (next[0] - node[0]) * k / kSamplesPerSegment;
          const double g = gray->GetValue(x);
          out.tf.addColor(x, g, g, g);
        }
        out.exact = false;
      }
    }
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
    const bool rgbSpace = ctf->GetColorSpace() == VTK_CTF_RGB;
    double node[6], next[6];
    for (int i = 0; i < n; ++i)
    {
      ctf->GetNodeValue(i, node);
      out.tf.addColor(node[0], node[1], node[2], node[3]);
      if (i + 1 < n && (!rgbSpace || !linearNode(node[4], node[5])))
      {
        ctf->GetNodeValue(i + 1, next);
        for (int k = 1; k < kSamplesPerSegment; ++k)
        {
          const double x = node[0] + (next[0] - node[0]) * k / kSamplesPerSegment;
          double c[3];
          ctf->GetColor(x, c);
          out.tf.addColor(x, c[0], c[1], c[2]);
        }
        out.exact = false;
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
                "discretization): its nonlinear segments are sampled " +
      std::to_string(kSamplesPerSegment) + " times each";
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
