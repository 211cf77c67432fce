#include "tvProjectedTetrahedraMapper.h"

#include "tvDiscontinuousTransferFunction.h"
#include "tvVolumeRenderingInternal.h"

#include "tetviz/mesh/Gradient.h"
#include "tetviz/render/ProjectedTetrahedra.h"

#include "vtkCamera.h"
#include "vtkCellCenterDepthSort.h"
#include "vtkFloatArray.h"
#include "vtkGarbageCollector.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLState.h"
#include "vtk_glew.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkVisibilitySort.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#if __has_include("tvPowerDiagramSort.h")
#include "tvPowerDiagramSort.h"
#define TV_HAVE_POWER_DIAGRAM_SORT 1
#endif

#include <algorithm>
#include <cmath>
#include <vector>

vtkStandardNewMacro(tvProjectedTetrahedraMapper);

struct tvProjectedTetrahedraMapper::Internals
{
  tvVolumeInternal::MeshCache mesh;
  tetviz::ProjectedTetrahedraRenderer renderer;
  vtkMTimeType rendererBuild = 0;
  vtkVolumeProperty* property = nullptr;
  vtkMTimeType propertyTime = 0;
  int model = -1;
  tvVolumeInternal::PropertyConversion conversion;
  std::vector<tetviz::Id> order;
  tetviz::VolumeImage image;
  std::vector<float> depth;
  vtkSmartPointer<tvDiscontinuousTransferFunction> dtf;
  std::vector<double> gradients; // vertex gradients (shaded surfaces)
  vtkMTimeType gradientsBuild = 0;
};

void tvProjectedTetrahedraMapper::SetDiscontinuousTransferFunction(tvDiscontinuousTransferFunction* dtf)
{
  if (this->Internal->dtf != dtf)
  {
    this->Internal->dtf = dtf;
    this->Modified();
  }
}

tvDiscontinuousTransferFunction* tvProjectedTetrahedraMapper::GetDiscontinuousTransferFunction()
{
  return this->Internal->dtf;
}

tvProjectedTetrahedraMapper::tvProjectedTetrahedraMapper()
  : Internal(new Internals)
{
#ifdef TV_HAVE_POWER_DIAGRAM_SORT
  // MPVO at once and the lifting in the background (AUTO): a first frame
  // never waits for a lifting; the power sort takes over once it is
  // certified (within 10 s), and its spheres are kept on the input.
  tvPowerDiagramSort* sort = tvPowerDiagramSort::New();
  sort->SetTimeLimit(10.0);
  sort->BackgroundLiftingOn();
  this->VisibilitySort = sort;
#else
  this->VisibilitySort = vtkCellCenterDepthSort::New();
#endif
}

tvProjectedTetrahedraMapper::~tvProjectedTetrahedraMapper()
{
  this->SetVisibilitySort(nullptr);
}

void tvProjectedTetrahedraMapper::SetVisibilitySort(vtkVisibilitySort* sort)
{
  vtkSetObjectBodyMacro(VisibilitySort, vtkVisibilitySort, sort);
}

void tvProjectedTetrahedraMapper::ReportReferences(vtkGarbageCollector* collector)
{
  this->Superclass::ReportReferences(collector);
  vtkGarbageCollectorReport(collector, this->VisibilitySort, "VisibilitySort");
}

void tvProjectedTetrahedraMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "VisibilitySort: " << (this->VisibilitySort ? this->VisibilitySort->GetClassName() : "(none)")
     << "\n";
  os << indent << "OpacityModel: " << (this->OpacityModel == ATTENUATION ? "ATTENUATION" : "ACCUMULATED") << "\n";
  os << indent << "OrderRepair: " << this->OrderRepair << "\n";
  os << indent << "SkipOrderRepairWhenExact: " << this->SkipOrderRepairWhenExact << "\n";
  os << indent << "LastOrderRepair: " << this->LastOrderRepair << "\n";
  os << indent << "ReuseProjection: " << this->ReuseProjection << "\n";
  os << indent << "OptimisticOrderRepair: " << this->OptimisticOrderRepair << "\n";
  os << indent << "LastProjectionReused: " << this->LastProjectionReused << "\n";
  os << indent << "TerminationTransmittance: " << this->TerminationTransmittance << "\n";
  os << indent << "IntermixIntersectingGeometry: " << this->IntermixIntersectingGeometry << "\n";
  os << indent << "TetrahedralizeNonTetCells: " << this->TetrahedralizeNonTetCells << "\n";
  os << indent << "AutoClippingRange: " << this->AutoClippingRange << "\n";
  os << indent << "LastSortTime: " << this->LastSortTime << "\n";
  os << indent << "LastRenderTime: " << this->LastRenderTime << " (set-up " << this->LastSetupTime << ", projection "
     << this->LastProjectionTime << ", binning " << this->LastBinningTime << ", tiles " << this->LastTileTime
     << ")\n";
  os << indent << "LastNumberOfFragments: " << this->LastNumberOfFragments << "\n";
  os << indent << "LastNumberOfOrderViolations: " << this->LastNumberOfOrderViolations << "\n";
  os << indent << "LastSortMethod: " << this->GetLastSortMethodName() << "\n";
  os << indent << "DiscontinuousTransferFunction: " << this->Internal->dtf.GetPointer() << "\n";
  os << indent << "DiscontinuityRendering: " << this->DiscontinuityRendering << "\n";
  os << indent << "C1Threshold: " << this->C1Threshold << ", C1Budget: " << this->C1Budget << "\n";
}

const char* tvProjectedTetrahedraMapper::GetLastSortMethodName()
{
  if (this->LastSortMethod == POWER_SORT)
    return "power";
  if (this->LastSortMethod == MPVO_SORT)
    return "MPVO";
  return this->VisibilitySort ? this->VisibilitySort->GetClassName() : "none";
}

void tvProjectedTetrahedraMapper::ReleaseGraphicsResources(vtkWindow*)
{
  // No graphics resources of its own: the image is copied with
  // vtkOpenGLRenderWindow::SetRGBAPixelData.
}

namespace
{
/// Bounds of `grid` after the volume's matrix.
void transformedBounds(vtkDataSet* grid, vtkMatrix4x4* m, double out[6])
{
  double b[6];
  grid->GetBounds(b);
  out[0] = out[2] = out[4] = HUGE_VAL;
  out[1] = out[3] = out[5] = -HUGE_VAL;
  for (int k = 0; k < 8; ++k)
  {
    double p[4] = { b[(k & 1) ? 1 : 0], b[(k & 2) ? 3 : 2], b[(k & 4) ? 5 : 4], 1.0 };
    double q[4];
    if (m)
    {
      m->MultiplyPoint(p, q);
    }
    else
    {
      std::copy(p, p + 4, q);
    }
    for (int c = 0; c < 3; ++c)
    {
      out[2 * c] = std::min(out[2 * c], q[c]);
      out[2 * c + 1] = std::max(out[2 * c + 1], q[c]);
    }
  }
}
} // namespace

bool tvProjectedTetrahedraMapper::RenderFrame(
  vtkCamera* camera, vtkVolume* volume, int width, int height, const float* depth, bool autoClip, vtkRenderer* ren)
{
  Internals& in = *this->Internal;
  vtkDataSet* input = this->GetDataSetInput();
  if (!input)
  {
    vtkErrorMacro("no input");
    return false;
  }
  if (this->BlendMode != vtkUnstructuredGridVolumeMapper::COMPOSITE_BLEND)
  {
    vtkErrorMacro("only composite blending is supported");
    return false;
  }
  if (!this->VisibilitySort)
  {
    vtkErrorMacro("no visibility sort");
    return false;
  }
  int cellFlag = 0;
  vtkDataArray* scalars = vtkAbstractMapper::GetScalars(
    input, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  if (scalars && cellFlag)
  {
    vtkErrorMacro("cell scalars are not supported: convert them with vtkCellDataToPointData");
    return false;
  }
  try
  {
    std::string notice;
    if (tvVolumeInternal::prepareMesh(input, scalars, 0, this->TetrahedralizeNonTetCells != 0, in.mesh, notice))
    {
      if (!notice.empty())
      {
        vtkWarningMacro(<< notice);
      }
      if (scalars->GetNumberOfComponents() > 1)
      {
        vtkWarningMacro("the scalars have " << scalars->GetNumberOfComponents()
                                            << " components: component 0 is rendered");
      }
    }
    if (in.rendererBuild != in.mesh.buildTime)
    {
      in.renderer.setMesh(in.mesh.bridge.view);
      in.rendererBuild = in.mesh.buildTime;
    }
    vtkVolumeProperty* property = volume->GetProperty();
    if (!property)
    {
      vtkErrorMacro("the volume has no property");
      return false;
    }
    const tetviz::OpacityModel model =
      this->OpacityModel == ATTENUATION ? tetviz::OpacityModel::Attenuation : tetviz::OpacityModel::Accumulated;
    if (property != in.property || property->GetMTime() != in.propertyTime || in.model != this->OpacityModel)
    {
      in.conversion = tvVolumeInternal::convertProperty(property, 0, model);
      in.model = this->OpacityModel;
      in.property = property;
      in.propertyTime = property->GetMTime();
      if (!in.conversion.note.empty())
      {
        vtkWarningMacro(<< in.conversion.note);
      }
    }

    tetviz::VolumeRenderSettings s;
    s.camera = tvVolumeInternal::toKernelCamera(camera);
    vtkMatrix4x4* matrix = volume->GetMatrix();
    if (autoClip)
    {
      double b[6];
      transformedBounds(in.mesh.grid, matrix, b);
      s.camera.resetClippingRange(b);
    }
    s.width = width;
    s.height = height;
    s.transferFunction = in.conversion.tf;
    s.unitDistance = in.conversion.unitDistance;
    s.opaqueDepth = depth;
    tetviz::DiscontinuousTransferFunction dtf;
    if (in.dtf)
    {
      dtf = in.dtf->GetKernelFunction(&in.conversion.tf, model);
      s.dtf = &dtf;
      s.shading = in.dtf->GetKernelShading();
      if (s.shading.enabled && dtf.hasSurfaces())
      {
        if (in.gradientsBuild != in.mesh.buildTime || in.gradients.empty())
        {
          in.gradients = tetviz::vertexGradients(in.mesh.bridge.view);
          in.gradientsBuild = in.mesh.buildTime;
        }
        s.gradients = in.gradients.data();
      }
    }

    // Visibility order (back to front) from the sort, on the tetrahedral grid.
    tetviz::Timer sortTimer;
    vtkVisibilitySort* sort = this->VisibilitySort;
    if (sort->GetInput() != in.mesh.grid)
    {
      sort->SetInput(in.mesh.grid);
    }
    sort->SetCamera(camera);
    sort->SetModelTransform(matrix);
    sort->SetDirectionToBackToFront();
    sort->SetMaxCellsReturned(1 << 20);
    const vtkMTimeType gridTime = in.mesh.grid->GetMTime();
    sort->InitTraversal();
    // A sort that stored its lifting on the grid (tvPowerDiagramSort's
    // background lifting) changed only its arrays: the mesh cache stays.
    if (in.mesh.grid->GetMTime() != gridTime && in.mesh.input == in.mesh.grid.GetPointer() &&
      in.mesh.inputTime == gridTime)
    {
      in.mesh.inputTime = in.mesh.grid->GetMTime();
    }
    in.order.clear();
    in.order.reserve(static_cast<std::size_t>(in.mesh.grid->GetNumberOfCells()));
    while (vtkIdTypeArray* cells = sort->GetNextCells())
    {
      const vtkIdType* p = cells->GetPointer(0);
      in.order.insert(in.order.end(), p, p + cells->GetNumberOfValues());
    }
    this->LastSortTime = sortTimer.seconds();

    bool identity = true;
    double m16[16];
    for (int r = 0; r < 4; ++r)
    {
      for (int c = 0; c < 4; ++c)
      {
        m16[4 * r + c] = matrix->GetElement(r, c);
        identity = identity && m16[4 * r + c] == (r == c ? 1.0 : 0.0);
      }
    }
    in.renderer.setModelMatrix(identity ? nullptr : m16);
    // An order the sort proves exact needs no repair.
    bool exactOrder = false;
    this->LastSortMethod = OTHER_SORT;
#ifdef TV_HAVE_POWER_DIAGRAM_SORT
    if (auto* power = tvPowerDiagramSort::SafeDownCast(sort))
    {
      exactOrder = power->GetLastOrderIsExact();
      this->LastSortMethod = power->GetLastMethod() == tvPowerDiagramSort::POWER ? POWER_SORT : MPVO_SORT;
    }
#endif
    this->LastOrderRepair = exactOrder && this->SkipOrderRepairWhenExact ? 0 : this->OrderRepair;
    in.renderer.options().orderRepair = this->LastOrderRepair;
    in.renderer.options().terminationTransmittance = this->TerminationTransmittance;
    in.renderer.options().dtfRendering = this->DiscontinuityRendering == TRIVIAL_FACET_BEHIND
      ? tetviz::DtfRendering::TrivialFacetBehind
      : this->DiscontinuityRendering == TRIVIAL_FACET_IN_FRONT ? tetviz::DtfRendering::TrivialFacetInFront
      : this->DiscontinuityRendering == VERTEX_COLORS          ? tetviz::DtfRendering::VertexColors
                                                               : tetviz::DtfRendering::Split;
    in.renderer.options().c1Threshold = this->C1Threshold;
    in.renderer.options().c1Budget = this->C1Budget;
    in.renderer.options().reuseProjection = this->ReuseProjection != 0;
    in.renderer.options().optimisticKBuffer = this->OptimisticOrderRepair != 0;

    tetviz::Monitor monitor;
    monitor.progress = [this](double f, const char*) { this->UpdateProgress(f); };
    vtkRenderWindow* win = ren ? ren->GetRenderWindow() : nullptr;
    monitor.abort = [this, win]() {
      return win ? win->CheckAbortStatus() != 0 : this->GetAbortExecute() != 0;
    };
    tetviz::Timer renderTimer;
    in.renderer.render(s, in.order.data(), static_cast<tetviz::Id>(in.order.size()), in.image, monitor);
    this->LastRenderTime = renderTimer.seconds();
    const tetviz::ProjectedTetrahedraStats& st = in.renderer.lastStats();
    this->LastSetupTime = st.setupSeconds;
    this->LastProjectionTime = st.projectionSeconds;
    this->LastBinningTime = st.binningSeconds;
    this->LastTileTime = st.tileSeconds;
    this->LastNumberOfFragments = st.fragments;
    this->LastNumberOfTerminatedFragments = st.terminatedFragments;
    this->LastProjectionReused = st.projectionReused ? 1 : 0;
    this->LastNumberOfOrderViolations = st.orderViolations;
    this->LastNumberOfOrderRepairTiles = st.kBufferTiles;
    this->LastNumberOfPixelsWithViolations = st.pixelsWithViolations;
    this->LastNumberOfTetrahedraDrawn = st.tetsDrawn;
    this->LastNumberOfTetrahedraClipped = st.tetsNearClipped;
    this->LastNumberOfTetrahedraCrossed = st.tetsCrossed;
    this->LastNumberOfSplitPieces = st.splitPieces;
    this->LastNumberOfIsosurfaceTriangles = st.isosurfaceTriangles;
    this->LastNumberOfSurfaceFragments = st.surfaceFragments;
    this->LastNumberOfLocalOrderViolations = st.localOrderViolations;
    this->LastNumberOfC1Candidates = st.c1Candidates;
    this->LastNumberOfC1Split = st.c1Split;
    this->LastMaximumColorError = st.c1MaxError;
  }
  catch (const tetviz::Aborted&)
  {
    return false;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return false;
  }
  return true;
}

void tvProjectedTetrahedraMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  Internals& in = *this->Internal;
  int width = 0, height = 0, x0 = 0, y0 = 0;
  ren->GetTiledSizeAndOrigin(&width, &height, &x0, &y0);
  if (width <= 0 || height <= 0)
  {
    return;
  }
  vtkCamera* camera = ren->GetActiveCamera();
  const float* depth = nullptr;
  if (this->IntermixIntersectingGeometry && ren->GetNumberOfPropsRendered() > 0)
  {
    vtkNew<vtkFloatArray> z;
    ren->GetRenderWindow()->GetZbufferData(x0, y0, x0 + width - 1, y0 + height - 1, z);
    if (z->GetNumberOfValues() == static_cast<vtkIdType>(width) * height)
    {
      tvVolumeInternal::zbufferToDepth(z->GetPointer(0), static_cast<std::size_t>(width) * height,
        tvVolumeInternal::toKernelCamera(camera), in.depth);
      depth = in.depth.data();
    }
  }
  if (!this->RenderFrame(camera, vol, width, height, depth, false, ren))
  {
    return;
  }
  if (ren->GetRenderWindow()->GetAbortRender())
  {
    return;
  }

  // Composite the premultiplied float image over the viewport, one image
  // pixel per window pixel: C + (1 - alpha) * framebuffer. (The ray-cast
  // mapper's vtkRayCastImageDisplayHelper draws a linearly filtered textured
  // quad, which resamples the image by up to half a pixel; a pixel copy with
  // premultiplied blending does not.) No depth test, no depth writes: the
  // rays already stopped at the opaque geometry's depth.
  vtkOpenGLRenderWindow* glwin = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
  if (!glwin)
  {
    vtkErrorMacro("tvProjectedTetrahedraMapper draws into OpenGL render windows only (use RenderToImage)");
    return;
  }
  vtkOpenGLState* state = glwin->GetState();
  vtkOpenGLState::ScopedglBlendFuncSeparate blendFunc(state);
  vtkOpenGLState::ScopedglEnableDisable blend(state, GL_BLEND);
  vtkOpenGLState::ScopedglEnableDisable depthTest(state, GL_DEPTH_TEST);
  vtkOpenGLState::ScopedglDepthMask depthMask(state);
  state->vtkglEnable(GL_BLEND);
  state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glwin->SetRGBAPixelData(x0, y0, x0 + width - 1, y0 + height - 1, in.image.rgba.data(), 0, 1);
}

int tvProjectedTetrahedraMapper::RenderToImage(
  vtkCamera* camera, vtkVolume* volume, int width, int height, vtkImageData* output)
{
  return this->RenderToImage(camera, volume, width, height, output, nullptr);
}

int tvProjectedTetrahedraMapper::RenderToImage(
  vtkCamera* camera, vtkVolume* volume, int width, int height, vtkImageData* output, vtkFloatArray* depthArray)
{
  const float* opaqueDepth = nullptr;
  if (depthArray)
  {
    if (depthArray->GetNumberOfValues() != static_cast<vtkIdType>(width) * height)
    {
      vtkErrorMacro("RenderToImage: the opaque depth array has " << depthArray->GetNumberOfValues()
                                                               << " values for " << width << "x" << height << " pixels");
      return 0;
    }
    opaqueDepth = depthArray->GetPointer(0);
  }
  if (!camera || !volume || !output)
  {
    vtkErrorMacro("RenderToImage needs a camera, a volume and an output image");
    return 0;
  }
  if (width <= 0 || height <= 0)
  {
    vtkErrorMacro("RenderToImage: bad image size " << width << "x" << height);
    return 0;
  }
  if (!this->RenderFrame(camera, volume, width, height, opaqueDepth, this->AutoClippingRange != 0, nullptr))
  {
    return 0;
  }
  tvVolumeInternal::toImageData(this->Internal->image, &this->Internal->renderer.violationMask(), output);
  return 1;
}
