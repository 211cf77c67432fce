/**
 * @class   tvPVProjectedTetrahedraRepresentation
 * @brief   ParaView's "TetViz Volume" representation: exact projected tetrahedra
 *
 * A vtkUnstructuredGridVolumeRepresentation whose volume mapper is always
 * tvProjectedTetrahedraMapper (registered under the name "TetViz"; the
 * SelectMapper property of the base representation is ignored). Everything
 * else is ParaView's: the preprocessing to tetrahedra, the colour map
 * (LookupTable) and opacity map (ScalarOpacityFunction) of the transfer
 * function editor, the scalar array selection, the LOD outline, and in
 * parallel the ordered compositing over a spatial partition that the base
 * class requests (NEED_ORDERED_COMPOSITING).
 *
 * The discontinuous transfer function options (thesis 4.3): isosurfaces
 * (value, r, g, b, opacity) added with AddIsosurface become a
 * tvDiscontinuousTransferFunction whose base is ParaView's colour and opacity
 * maps; DiscontinuityRendering chooses how the mapper renders them (0 split
 * on the fly, the default; 1 trivial facet behind; 2 trivial facet in front;
 * 3 vertex colours). With no isosurface the mapper renders the maps alone.
 *
 * Threads: making the representation caps the TBB threads of the process at
 * cores / ranks on the machine under MPI (tvPVThreads.h; TETVIZ_THREADS
 * overrides), so that N ranks on one machine do not run N threads per core.
 * With TETVIZ_PV_TIMING=1 in the environment every rank prints, per frame,
 * its mapper's sort and render seconds and the wall time of the whole
 * mapper call to stderr ("tetviz-timing rank R threads T sort S render R
 * mapper M"), to tell the ranks' own work from ParaView's compositing.
 */
#ifndef tvPVProjectedTetrahedraRepresentation_h
#define tvPVProjectedTetrahedraRepresentation_h

#include "tvPVRepresentationModule.h" // For export macro
#include "vtkNew.h"                   // For vtkNew
#include "vtkSmartPointer.h"           // For vtkSmartPointer
#include "vtkUnstructuredGridVolumeRepresentation.h"

class tvDiscontinuousTransferFunction;
class tvProjectedTetrahedraMapper;

class TVPVREPRESENTATION_EXPORT tvPVProjectedTetrahedraRepresentation
  : public vtkUnstructuredGridVolumeRepresentation
{
public:
  static tvPVProjectedTetrahedraRepresentation* New();
  vtkTypeMacro(tvPVProjectedTetrahedraRepresentation, vtkUnstructuredGridVolumeRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Always selects the TetViz mapper, whatever the name.
  void SetActiveVolumeMapper(const char*) override;

  ///@{
  /// Forwarded to tvProjectedTetrahedraMapper.
  void SetDiscontinuityRendering(int mode);
  void SetTerminationTransmittance(double t);
  void SetOrderRepair(int n);
  void SetIntermixIntersectingGeometry(int on);
  ///@}

  ///@{
  /// Isosurfaces of the discontinuous transfer function (value, r, g, b, a).
  void AddIsosurface(double value, double r, double g, double b, double a);
  void RemoveAllIsosurfaces();
  ///@}

  ///@{
  /// Shading of the DTF's isosurfaces (tvDiscontinuousTransferFunction).
  void SetIsosurfaceShading(int on);
  ///@}

  /// The mapper (for statistics in scripts run on the render server).
  tvProjectedTetrahedraMapper* GetTetVizMapper();

protected:
  tvPVProjectedTetrahedraRepresentation();
  ~tvPVProjectedTetrahedraRepresentation() override;

  void UpdateMapperParameters() override;

  vtkSmartPointer<tvProjectedTetrahedraMapper> TetVizMapper;
  vtkNew<tvDiscontinuousTransferFunction> DTF;

private:
  tvPVProjectedTetrahedraRepresentation(const tvPVProjectedTetrahedraRepresentation&) = delete;
  void operator=(const tvPVProjectedTetrahedraRepresentation&) = delete;
};

#endif
