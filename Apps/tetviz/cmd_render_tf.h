// The transfer functions of `tetviz render` (cmd_render.cxx): a
// transfer-function file (TetViz's format or a ParaView colour-map preset,
// Apps/tetviz/transfer-function.md), the default one from the data's range,
// and the discontinuous transfer function of --dtf / --iso.
#pragma once

#include "tvCli.h"

#include <vtkSmartPointer.h>

#include <string>
#include <vector>

class tvDiscontinuousTransferFunction;
class vtkVolumeProperty;

namespace tvrender
{
struct TransferFunctionOptions
{
  std::string tf;              ///< --tf FILE
  std::string tfName;          ///< --tf-name: one preset of a file holding several
  double unitDistance = 0.0;   ///< > 0 overrides the file
  std::vector<std::string> iso; ///< --iso values
  std::string isoScale = "absolute";
  std::string dtf;             ///< --dtf FILE
  bool shade = false;
};

/// A vtkVolumeProperty from the transfer-function file o.tf; `info` describes it.
vtkSmartPointer<vtkVolumeProperty> loadTransferFunction(
  const TransferFunctionOptions& o, const double range[2], double diagonal, tvcli::json& info);

/// The transfer function used without --tf: ParaView's default colour map
/// over the data's range and a linear opacity ramp (see cmd_render_tf.cxx).
vtkSmartPointer<vtkVolumeProperty> defaultTransferFunction(
  const TransferFunctionOptions& o, const double range[2], double diagonal, tvcli::json& info);

/// The discontinuous transfer function of o.dtf and o.iso; `base` receives a
/// volume property made from the file's own base when it has one.
vtkSmartPointer<tvDiscontinuousTransferFunction> loadDtf(const TransferFunctionOptions& o,
  const double range[2], double diagonal, tvcli::json& info, vtkSmartPointer<vtkVolumeProperty>& base);
} // namespace tvrender
