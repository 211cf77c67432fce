#include "tvPVProjectedTetrahedraRepresentation.h"

#include "tvDiscontinuousTransferFunction.h"
#include "tvProjectedTetrahedraMapper.h"

#include "tvPVThreads.h"

#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>

namespace
{
constexpr const char* MapperName = "TetViz";

/// The mapper, with the per-rank timing line of TETVIZ_PV_TIMING.
class TimedMapper : public tvProjectedTetrahedraMapper
{
public:
  static TimedMapper* New();
  vtkTypeMacro(TimedMapper, tvProjectedTetrahedraMapper);
  void Render(vtkRenderer* ren, vtkVolume* vol) override
  {
    if (!this->Timing)
    {
      this->Superclass::Render(ren, vol);
      return;
    }
    const auto t0 = std::chrono::steady_clock::now();
    this->Superclass::Render(ren, vol);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    vtkMultiProcessController* c = vtkMultiProcessController::GetGlobalController();
    std::fprintf(stderr, "tetviz-timing rank %d threads %d sort %.4f render %.4f mapper %.4f\n",
      c ? c->GetLocalProcessId() : 0, tvPVLimitThreads(), this->GetLastSortTime(), this->GetLastRenderTime(),
      wall);
    std::fflush(stderr);
  }

protected:
  TimedMapper()
  {
    const char* t = std::getenv("TETVIZ_PV_TIMING");
    this->Timing = t && *t && *t != '0';
  }
  bool Timing = false;
};
vtkStandardNewMacro(TimedMapper);
}

vtkStandardNewMacro(tvPVProjectedTetrahedraRepresentation);

tvPVProjectedTetrahedraRepresentation::tvPVProjectedTetrahedraRepresentation()
  : TetVizMapper(vtkSmartPointer<TimedMapper>::New())
{
  tvPVLimitThreads();
  this->AddVolumeMapper(MapperName, this->TetVizMapper);
  this->Superclass::SetActiveVolumeMapper(MapperName);
}

tvPVProjectedTetrahedraRepresentation::~tvPVProjectedTetrahedraRepresentation() = default;

void tvPVProjectedTetrahedraRepresentation::SetActiveVolumeMapper(const char*)
{
  this->Superclass::SetActiveVolumeMapper(MapperName);
}

tvProjectedTetrahedraMapper* tvPVProjectedTetrahedraRepresentation::GetTetVizMapper()
{
  return this->TetVizMapper;
}

void tvPVProjectedTetrahedraRepresentation::SetDiscontinuityRendering(int mode)
{
  this->TetVizMapper->SetDiscontinuityRendering(mode);
  this->MarkModified();
}

void tvPVProjectedTetrahedraRepresentation::SetTerminationTransmittance(double t)
{
  this->TetVizMapper->SetTerminationTransmittance(t);
  this->MarkModified();
}

void tvPVProjectedTetrahedraRepresentation::SetOrderRepair(int n)
{
  this->TetVizMapper->SetOrderRepair(n);
  this->MarkModified();
}

void tvPVProjectedTetrahedraRepresentation::SetIntermixIntersectingGeometry(int on)
{
  this->TetVizMapper->SetIntermixIntersectingGeometry(on != 0);
  this->MarkModified();
}

void tvPVProjectedTetrahedraRepresentation::AddIsosurface(
  double value, double r, double g, double b, double a)
{
  this->DTF->AddIsosurface(value, r, g, b, a);
  this->MarkModified();
}

void tvPVProjectedTetrahedraRepresentation::RemoveAllIsosurfaces()
{
  this->DTF->RemoveAllDiscontinuities();
  this->MarkModified();
}

void tvPVProjectedTetrahedraRepresentation::SetIsosurfaceShading(int on)
{
  this->DTF->SetShading(on != 0);
  this->MarkModified();
}

void tvPVProjectedTetrahedraRepresentation::UpdateMapperParameters()
{
  // ParaView's array selection, colour map and opacity map (the volume
  // property): the base class does it for the active mapper, ours.
  this->Superclass::UpdateMapperParameters();
  // The DTF has no base of its own: the volume property's maps are its base.
  this->TetVizMapper->SetDiscontinuousTransferFunction(
    this->DTF->GetNumberOfDiscontinuities() > 0 ? this->DTF.GetPointer() : nullptr);
}

void tvPVProjectedTetrahedraRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Isosurfaces: " << this->DTF->GetNumberOfDiscontinuities() << "\n";
}
