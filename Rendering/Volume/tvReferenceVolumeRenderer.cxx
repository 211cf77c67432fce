#include "tvReferenceVolumeRenderer.h"

#include "tvDiscontinuousTransferFunction.h"
#include "tvVolumeRenderingInternal.h"

#include "tetviz/mesh/Gradient.h"
#include "tetviz/render/PointTransferFunction.h"
#include "tetviz/render/ReferenceRenderer.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataObject.h"
#include "vtkDataSet.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkVolumeProperty.h"

#include <algorithm>

namespace
{
/// The volume property's functions (component 0) as VTK evaluates them:
/// what the reference integrates, independent of convertProperty().
/// GetColor / GetValue only read the functions (safe from several threads).
class VtkPropertyFunction final : public tetviz::PointTransferFunction
{
public:
  VtkPropertyFunction(vtkVolumeProperty* p, tetviz::OpacityModel model)
    : Model(model)
  {
    this->Opacity = p->GetScalarOpacity(0);
    if (!this->Opacity || this->Opacity->GetSize() == 0)
    {
      throw tetviz::Error("the volume property's scalar opacity function has no node");
    }
    if (p->GetColorChannels(0) == 1)
    {
      this->Gray = p->GetGrayTransferFunction(0);
      if (!this->Gray || this->Gray->GetSize() == 0)
      {
        throw tetviz::Error("the volume property's gray transfer function has no node");
      }
    }
    else
    {
      this->Color = p->GetRGBTransferFunction(0);
      if (!this->Color || this->Color->GetSize() == 0)
      {
        throw tetviz::Error("the volume property's colour transfer function has no node");
      }
    }
    auto nodes = [this](vtkPiecewiseFunction* f) {
      double v[4];
      for (int i = 0; i < f->GetSize(); ++i)
      {
        f->GetNodeValue(i, v);
        this->Kinks.push_back(v[0]);
      }
    };
    nodes(this->Opacity);
    if (this->Gray)
    {
      nodes(this->Gray);
    }
    else
    {
      double v[6];
      for (int i = 0; i < this->Color->GetSize(); ++i)
      {
        this->Color->GetNodeValue(i, v);
        this->Kinks.push_back(v[0]);
      }
    }
    std::sort(this->Kinks.begin(), this->Kinks.end());
    this->Kinks.erase(std::unique(this->Kinks.begin(), this->Kinks.end()), this->Kinks.end());
  }
  void evaluate(double s, double rgb[3], double& a) const override
  {
    if (this->Gray)
    {
      rgb[0] = rgb[1] = rgb[2] = this->Gray->GetValue(s);
    }
    else
    {
      this->Color->GetColor(s, rgb);
    }
    a = this->Opacity->GetValue(s);
  }
  const std::vector<double>& kinks() const override { return this->Kinks; }
  tetviz::OpacityModel opacityModel() const override { return this->Model; }

private:
  vtkPiecewiseFunction* Opacity = nullptr;
  vtkPiecewiseFunction* Gray = nullptr;
  vtkColorTransferFunction* Color = nullptr;
  tetviz::OpacityModel Model;
  std::vector<double> Kinks;
};
} // namespace

vtkStandardNewMacro(tvReferenceVolumeRenderer);
vtkCxxSetObjectMacro(tvReferenceVolumeRenderer, Camera, vtkCamera);
vtkCxxSetObjectMacro(tvReferenceVolumeRenderer, VolumeProperty, vtkVolumeProperty);
vtkCxxSetObjectMacro(tvReferenceVolumeRenderer, DiscontinuousTransferFunction, tvDiscontinuousTransferFunction);

struct tvReferenceVolumeRenderer::Internals
{
  tvVolumeInternal::MeshCache mesh;
  tetviz::ReferenceRenderer renderer;
  vtkMTimeType rendererBuild = 0;
  std::vector<double> gradients;
  vtkMTimeType gradientsBuild = 0;
};

tvReferenceVolumeRenderer::tvReferenceVolumeRenderer()
  : Internal(new Internals)
{
  this->SetNumberOfInputPorts(1);
  this->SetNumberOfOutputPorts(1);
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS);
}

tvReferenceVolumeRenderer::~tvReferenceVolumeRenderer()
{
  this->SetCamera(nullptr);
  this->SetVolumeProperty(nullptr);
  this->SetDiscontinuousTransferFunction(nullptr);
}

vtkMTimeType tvReferenceVolumeRenderer::GetMTime()
{
  vtkMTimeType t = this->Superclass::GetMTime();
  if (this->Camera)
  {
    t = std::max(t, this->Camera->GetMTime());
  }
  if (this->VolumeProperty)
  {
    t = std::max(t, this->VolumeProperty->GetMTime());
  }
  if (this->DiscontinuousTransferFunction)
  {
    t = std::max(t, this->DiscontinuousTransferFunction->GetMTime());
  }
  return t;
}

void tvReferenceVolumeRenderer::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Camera: " << this->Camera << "\n";
  os << indent << "VolumeProperty: " << this->VolumeProperty << "\n";
  os << indent << "Size: " << this->Size[0] << " x " << this->Size[1] << "\n";
  os << indent << "Tolerance: " << this->Tolerance << "\n";
  os << indent << "OpacityModel: " << (this->OpacityModel == ATTENUATION ? "ATTENUATION" : "ACCUMULATED") << "\n";
  os << indent << "AutoClippingRange: " << this->AutoClippingRange << "\n";
  os << indent << "TetrahedralizeNonTetCells: " << this->TetrahedralizeNonTetCells << "\n";
  os << indent << "LastRenderTime: " << this->LastRenderTime << "\n";
  os << indent << "LastNumberOfSegments: " << this->LastNumberOfSegments << "\n";
}

int tvReferenceVolumeRenderer::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  return 1;
}

int tvReferenceVolumeRenderer::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  const int extent[6] = { 0, std::max(this->Size[0], 1) - 1, 0, std::max(this->Size[1], 1) - 1, 0, 0 };
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  const double origin[3] = { 0, 0, 0 }, spacing[3] = { 1, 1, 1 };
  outInfo->Set(vtkDataObject::ORIGIN(), origin, 3);
  outInfo->Set(vtkDataObject::SPACING(), spacing, 3);
  vtkDataObject::SetPointDataActiveScalarInfo(outInfo, VTK_FLOAT, 4);
  return 1;
}

int tvReferenceVolumeRenderer::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataSet* input = vtkDataSet::GetData(inputVector[0], 0);
  vtkImageData* output = vtkImageData::GetData(outputVector, 0);
  if (!this->Camera)
  {
    vtkErrorMacro("no camera");
    return 0;
  }
  if (!this->VolumeProperty)
  {
    vtkErrorMacro("no volume property");
    return 0;
  }
  if (this->Size[0] <= 0 || this->Size[1] <= 0)
  {
    vtkErrorMacro("bad image size " << this->Size[0] << "x" << this->Size[1]);
    return 0;
  }
  vtkDataArray* scalars = input ? this->GetInputArrayToProcess(0, input) : nullptr;
  Internals& in = *this->Internal;
  tetviz::VolumeImage image;
  const auto status = tvKernelBridge::runKernel(this, "tvReferenceVolumeRenderer", [&]() {
    std::string notice;
    if (tvVolumeInternal::prepareMesh(
          input, scalars, 0, this->TetrahedralizeNonTetCells != 0, in.mesh, notice) &&
      !notice.empty())
    {
      vtkWarningMacro(<< notice);
    }
    const tetviz::Monitor monitor = tvKernelBridge::makeMonitor(this);
    if (in.rendererBuild != in.mesh.buildTime)
    {
      in.renderer.setMesh(in.mesh.bridge.view, monitor);
      in.rendererBuild = in.mesh.buildTime;
    }
    const tetviz::OpacityModel model =
      this->OpacityModel == ATTENUATION ? tetviz::OpacityModel::Attenuation : tetviz::OpacityModel::Accumulated;
    tetviz::VolumeRenderSettings s;
    s.camera = tvVolumeInternal::toKernelCamera(this->Camera);
    if (this->AutoClippingRange)
    {
      double b[6];
      in.mesh.grid->GetBounds(b);
      s.camera.resetClippingRange(b);
    }
    s.width = this->Size[0];
    s.height = this->Size[1];
    s.unitDistance = this->VolumeProperty->GetScalarOpacityUnitDistance(0);
    // Without a DTF the kernel integrates VTK's own functions.
    const VtkPropertyFunction vtkFunctions(this->VolumeProperty, model);
    s.pointFunction = &vtkFunctions;
    tetviz::DiscontinuousTransferFunction dtf;
    if (this->DiscontinuousTransferFunction)
    {
      // The DTF's base (where it has none of its own) is the property's
      // functions, converted as the mapper converts them.
      tvVolumeInternal::PropertyConversion conv = tvVolumeInternal::convertProperty(this->VolumeProperty, 0, model);
      if (!conv.note.empty())
      {
        vtkWarningMacro(<< conv.note);
      }
      dtf = this->DiscontinuousTransferFunction->GetKernelFunction(&conv.tf, model);
      s.dtf = &dtf;
      s.shading = this->DiscontinuousTransferFunction->GetKernelShading();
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
    in.renderer.setTolerance(this->Tolerance);
    image = in.renderer.render(s, monitor);
    const tetviz::ReferenceRenderStats& st = in.renderer.lastStats();
    this->LastRenderTime = st.seconds;
    this->LastNumberOfSegments = st.segments;
    this->LastMaximumSegmentsPerPixel = st.maxSegmentsPerPixel;
    this->LastNumberOfDegenerateTets = in.renderer.numberOfDegenerateTets();
  });
  if (status == tvKernelBridge::KernelStatus::Failed)
  {
    return 0;
  }
  if (status == tvKernelBridge::KernelStatus::Aborted)
  {
    return 1;
  }
  tvVolumeInternal::toImageData(image, nullptr, output);
  return 1;
}
