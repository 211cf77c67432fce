/**
 * @class   tvReferenceVolumeRenderer
 * @brief   reference (ground-truth) direct volume rendering of a tetrahedral grid into an image
 *
 * A vtkImageAlgorithm: its input (port 0) is any vtkDataSet whose cells are
 * tetrahedra (other 3D cells are tetrahedralized with a warning, or refused
 * with TetrahedralizeNonTetCells off), rendered as seen by Camera with the
 * transfer functions of VolumeProperty (component 0) into an image of Size
 * pixels. The kernel, tetviz::ReferenceRenderer, finds for every pixel ray
 * every tetrahedron it crosses (BVH over the tetrahedra, exact ray-tetrahedron
 * intervals, degenerate and zero-volume tetrahedra, duplicated points and
 * non-convex boundaries handled), sorts the segments by depth and integrates
 * the emission-absorption model on each by adaptive Gauss-Kronrod
 * quadrature (emission and optical depth) to Tolerance (default 1e-6 per
 * colour channel and pixel). Colour and opacity come from VTK itself, along
 * every ray: vtkColorTransferFunction::GetColor (or the gray function's
 * GetValue) and vtkPiecewiseFunction::GetValue, so any colour space, scale,
 * midpoint, sharpness and clamping are VTK's; nothing is shared with the
 * mapper's conversion of the property. The extinction is the one of
 * OpacityModel, computed at each point: ACCUMULATED (default) -ln(1 - a)/u as
 * vtkVolumeProperty documents it, opaque where a >= 1 - 1e-6 (the ray stops
 * there with the colour where it enters); ATTENUATION a/u. With a
 * DiscontinuousTransferFunction its block functions are integrated instead
 * (from their node lists). Slow by design; it is what
 * tvProjectedTetrahedraMapper is measured against.
 *
 * Output point arrays: "RGBA" (float, premultiplied colour and alpha over
 * transparent black, the active scalars), "RGBA8" (unsigned char, the same
 * rounded) and "SegmentCount" (int: segments found per pixel); row 0 at the
 * bottom, as the image of a render window.
 *
 * The scalars are the input array to process (default: the active point
 * scalars). With AutoClippingRange (default on) the near and far planes are
 * set from the input's bounds as vtkRenderer::ResetCameraClippingRange does
 * (the camera is not modified); the near plane clips the rays, so a camera
 * inside the mesh sees everything in front of it.
 */
#ifndef tvReferenceVolumeRenderer_h
#define tvReferenceVolumeRenderer_h

#include "tvRenderingVolumeModule.h" // For export macro

#include "vtkImageAlgorithm.h"

#include <memory> // For std::unique_ptr

class tvDiscontinuousTransferFunction;
class vtkCamera;
class vtkVolumeProperty;

class TVRENDERINGVOLUME_EXPORT tvReferenceVolumeRenderer : public vtkImageAlgorithm
{
public:
  static tvReferenceVolumeRenderer* New();
  vtkTypeMacro(tvReferenceVolumeRenderer, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The camera (required).
  virtual void SetCamera(vtkCamera* camera);
  vtkGetObjectMacro(Camera, vtkCamera);
  ///@}

  ///@{
  /// The transfer functions and opacity unit distance (required).
  virtual void SetVolumeProperty(vtkVolumeProperty* property);
  vtkGetObjectMacro(VolumeProperty, vtkVolumeProperty);
  ///@}

  ///@{
  /// A Discontinuous Transfer Function replacing the property's functions
  /// (they are its base when it has none; the property's unit distance is
  /// used): evaluated exactly, every ray segment cut where it crosses a
  /// discontinuity, each part integrated with its block's function and the
  /// surface composited (shaded as the DTF says) at the crossing.
  virtual void SetDiscontinuousTransferFunction(tvDiscontinuousTransferFunction* dtf);
  vtkGetObjectMacro(DiscontinuousTransferFunction, tvDiscontinuousTransferFunction);
  ///@}

  ///@{
  /// Image size in pixels (default 256 x 256).
  vtkSetVector2Macro(Size, int);
  vtkGetVector2Macro(Size, int);
  ///@}

  /// Optical model (as tvProjectedTetrahedraMapper's).
  enum
  {
    ACCUMULATED = 0,
    ATTENUATION = 1
  };
  ///@{
  /// Default ACCUMULATED.
  vtkSetClampMacro(OpacityModel, int, ACCUMULATED, ATTENUATION);
  vtkGetMacro(OpacityModel, int);
  void SetOpacityModelToAccumulated() { this->SetOpacityModel(ACCUMULATED); }
  void SetOpacityModelToAttenuation() { this->SetOpacityModel(ATTENUATION); }
  ///@}

  ///@{
  /// Quadrature tolerance per colour channel and pixel (default 1e-6).
  vtkSetClampMacro(Tolerance, double, 1e-14, 1.0);
  vtkGetMacro(Tolerance, double);
  ///@}

  ///@{
  /// Clipping range from the input's bounds (default on).
  vtkSetMacro(AutoClippingRange, vtkTypeBool);
  vtkGetMacro(AutoClippingRange, vtkTypeBool);
  vtkBooleanMacro(AutoClippingRange, vtkTypeBool);
  ///@}

  ///@{
  /// Tetrahedralize non-tetrahedral cells with a warning (default on).
  vtkSetMacro(TetrahedralizeNonTetCells, vtkTypeBool);
  vtkGetMacro(TetrahedralizeNonTetCells, vtkTypeBool);
  vtkBooleanMacro(TetrahedralizeNonTetCells, vtkTypeBool);
  ///@}

  ///@{
  /// Figures of the last execution.
  vtkGetMacro(LastRenderTime, double);
  vtkGetMacro(LastNumberOfSegments, vtkIdType);
  vtkGetMacro(LastMaximumSegmentsPerPixel, int);
  vtkGetMacro(LastNumberOfDegenerateTets, vtkIdType);
  ///@}

  /// Includes the camera's and the property's modification times.
  vtkMTimeType GetMTime() override;

protected:
  tvReferenceVolumeRenderer();
  ~tvReferenceVolumeRenderer() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  vtkCamera* Camera = nullptr;
  vtkVolumeProperty* VolumeProperty = nullptr;
  tvDiscontinuousTransferFunction* DiscontinuousTransferFunction = nullptr;
  int Size[2] = { 256, 256 };
  double Tolerance = 1e-6;
  int OpacityModel = ACCUMULATED;
  vtkTypeBool AutoClippingRange = 1;
  vtkTypeBool TetrahedralizeNonTetCells = 1;

  double LastRenderTime = 0.0;
  vtkIdType LastNumberOfSegments = 0;
  int LastMaximumSegmentsPerPixel = 0;
  vtkIdType LastNumberOfDegenerateTets = 0;

private:
  tvReferenceVolumeRenderer(const tvReferenceVolumeRenderer&) = delete;
  void operator=(const tvReferenceVolumeRenderer&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
