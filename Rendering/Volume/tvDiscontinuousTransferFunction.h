/**
 * @class   tvDiscontinuousTransferFunction
 * @brief   a transfer function with C0 discontinuities and isosurfaces (thesis 4.3)
 *
 * A Discontinuous Transfer Function (DTF): piecewise linear colour and
 * opacity (a continuous "base", the same functions as a vtkVolumeProperty's
 * vtkColorTransferFunction + vtkPiecewiseFunction) with a finite set of C0
 * discontinuities, each with its left limit, its value at the point (the
 * colour and opacity of the isosurface there) and its right limit, all RGBA.
 * An isosurface inside a continuous volume is a discontinuity whose limits
 * are the base's values (AddIsosurface); a jump of the volume's colour or
 * opacity without a surface has a value of opacity 0 (AddJump). The kernel
 * class is tetviz::DiscontinuousTransferFunction
 * (Kernel/include/tetviz/split/DiscontinuousTransferFunction.h, where the optical
 * meaning of every value is given): the block functions between the
 * discontinuities take the one-sided limits at their ends, and a surface's
 * opacity is a fraction in [0, 1].
 *
 * Given to tvProjectedTetrahedraMapper or tvReferenceVolumeRenderer with
 * SetDiscontinuousTransferFunction, it replaces the volume property's
 * functions; when the DTF has no base of its own (HasBase() false) the
 * property's colour and opacity functions are its base (so isosurfaces can
 * be added to any volume rendering). The property's opacity unit distance
 * is used in either case. Surfaces are shaded (Shading on) with a headlight
 * and the interpolated vertex gradients, the same model in both renderers:
 * colour = c (Ambient + Diffuse |n.l|) + Specular |n.l|^SpecularPower.
 *
 * Conversion with VTK's functions: SetBase copies a colour and an opacity
 * function (piecewise linear in RGB: exact; other colour spaces or
 * midpoint/sharpness are sampled, as the renderers do); BuildFromVTK reads
 * jumps encoded as two nodes closer than a tolerance (VTK's functions cannot
 * hold a jump otherwise); ConvertToVTK writes the DTF back that way (each
 * jump as two nodes JumpWidth apart; the surfaces have no VTK equivalent and
 * are dropped). The JSON form the command line reads is in
 * Apps/tetviz/transfer-function.md.
 */
#ifndef tvDiscontinuousTransferFunction_h
#define tvDiscontinuousTransferFunction_h

#include "tvRenderingVolumeModule.h" // For export macro

#include "vtkObject.h"

#include <memory> // For std::unique_ptr

#ifndef __VTK_WRAP__
#include "tetviz/split/DiscontinuousTransferFunction.h" // For the kernel function
#endif

class vtkColorTransferFunction;
class vtkPiecewiseFunction;

class TVRENDERINGVOLUME_EXPORT tvDiscontinuousTransferFunction : public vtkObject
{
public:
  static tvDiscontinuousTransferFunction* New();
  vtkTypeMacro(tvDiscontinuousTransferFunction, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The continuous base: copies the nodes of a colour and an opacity
  /// function (either may be null: that part is left as it was). Returns 0
  /// (with an error) on an empty function.
  int SetBase(vtkColorTransferFunction* color, vtkPiecewiseFunction* opacity);
  void AddBaseColor(double x, double r, double g, double b);
  void AddBaseOpacity(double x, double a);
  void RemoveBase();
  /// True when the base has both colour and opacity nodes.
  bool HasBase();
  ///@}

  ///@{
  /// Discontinuities (one at an existing abscissa replaces it). RGBA values:
  /// colour in [0,1], opacity >= 0 for the limits (attenuation per unit
  /// distance), in [0,1] for the surface value.
  void AddDiscontinuity(double x, const double left[4], const double value[4], const double right[4]);
  void AddIsosurface(double x, double r, double g, double b, double a);
  void AddJump(double x, const double left[4], const double right[4]);
  void RemoveAllDiscontinuities();
  int GetNumberOfDiscontinuities();
  double GetDiscontinuityValue(int i);
  /// The limits and value of discontinuity i (an isosurface's limits are the
  /// base's values at x). Returns 0 when i is out of range.
  int GetDiscontinuity(int i, double left[4], double value[4], double right[4]);
  ///@}

  ///@{
  /// Evaluation (RGBA): the value, the left and the right limits at x.
  /// Returns 0 (with an error) when the function is not usable (no base).
  int GetValue(double x, double rgba[4]);
  int GetLeftLimit(double x, double rgba[4]);
  int GetRightLimit(double x, double rgba[4]);
  ///@}

  ///@{
  /// VTK functions with jumps encoded as close node pairs: BuildFromVTK makes
  /// the base from the two functions and turns every pair of nodes (of
  /// either) closer than `tolerance` into a jump (limits: the two nodes'
  /// values; no surface); ConvertToVTK writes the base with every
  /// discontinuity as two nodes JumpWidth apart (the surfaces are dropped).
  int BuildFromVTK(vtkColorTransferFunction* color, vtkPiecewiseFunction* opacity, double tolerance);
  int ConvertToVTK(vtkColorTransferFunction* color, vtkPiecewiseFunction* opacity);
  vtkSetClampMacro(JumpWidth, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(JumpWidth, double);
  ///@}

  ///@{
  /// Shading of the surfaces (default off; see the class description).
  vtkSetMacro(Shading, vtkTypeBool);
  vtkGetMacro(Shading, vtkTypeBool);
  vtkBooleanMacro(Shading, vtkTypeBool);
  vtkSetClampMacro(Ambient, double, 0.0, 1.0);
  vtkGetMacro(Ambient, double);
  vtkSetClampMacro(Diffuse, double, 0.0, 1.0);
  vtkGetMacro(Diffuse, double);
  vtkSetClampMacro(Specular, double, 0.0, 1.0);
  vtkGetMacro(Specular, double);
  vtkSetClampMacro(SpecularPower, double, 0.0, 1000.0);
  vtkGetMacro(SpecularPower, double);
  ///@}

#ifndef __VTK_WRAP__
  /// The kernel function, compiled, with `fallbackBase` as its base when it
  /// has none of its own. Throws tetviz::Error when it cannot be compiled.
  /// `model`: the optical model of the blocks' opacity (the renderer's).
  tetviz::DiscontinuousTransferFunction GetKernelFunction(const tetviz::TransferFunction* fallbackBase,
    tetviz::OpacityModel model = tetviz::OpacityModel::Accumulated) const;
  tetviz::SurfaceShading GetKernelShading() const;
#endif

protected:
  tvDiscontinuousTransferFunction();
  ~tvDiscontinuousTransferFunction() override;

  double JumpWidth = 1e-6;
  vtkTypeBool Shading = 0;
  double Ambient = 0.25;
  double Diffuse = 0.75;
  double Specular = 0.0;
  double SpecularPower = 20.0;

private:
  tvDiscontinuousTransferFunction(const tvDiscontinuousTransferFunction&) = delete;
  void operator=(const tvDiscontinuousTransferFunction&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
