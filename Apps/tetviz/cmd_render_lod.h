// `tetviz render MODEL --lod-budget SECONDS`: levels of detail of a
// multiresolution model over a turntable of frames (cmd_render_lod.cxx), the
// part of `tetviz render` that cmd_render.cxx calls.
#pragma once

#include "tvCli.h"

#include <vtkSmartPointer.h>

#include <functional>
#include <sstream>
#include <string>

class tvProjectedTetrahedraMapper;
class vtkCamera;
class vtkDataSet;
class vtkImageData;
class vtkUnstructuredGrid;
class vtkVolumeProperty;

namespace tvrender
{
struct LodOptions
{
  double budget = 0.0;     ///< > 0: render levels of detail within this many seconds per moving frame
  int frames = 36;         ///< moving frames of the turntable (360 degrees), then one still frame
  double stillError = 0.0; ///< accuracy of the still frame, percent
  long long initialTets = 20000;
  bool writeFrames = false; ///< also write every moving frame as OUT-NNN.png
};

/// Adds --lod-budget, --lod-frames, --lod-still-error, --lod-initial-tets, --lod-write-frames.
void addLodOptions(CLI::App& app, LodOptions& o);

/// The model to render with levels of detail: a .vtu of `tetviz multires
/// build` or a .tvstream (a prefix loads as a coarser model); exit 2 when the
/// file is not a multiresolution model.
vtkSmartPointer<vtkUnstructuredGrid> readModel(const tvcli::ReadOptions& read);

struct LodRender
{
  vtkUnstructuredGrid* model = nullptr;
  vtkVolumeProperty* property = nullptr;
  vtkCamera* camera = nullptr; ///< the view of frame 0; frame k turns it by 360 k / frames degrees
  int width = 0, height = 0;
  std::string out;
  /// Sets the mapper up as a plain render would (sort, optical model, DTF).
  std::function<void(tvProjectedTetrahedraMapper*)> configure;
  std::function<void(vtkImageData*, const std::string&)> writePng;
};

/// For a mapper whose frame is drawn at once (a single frame, or each level
/// of a turntable: a new mesh each time), the default sort
/// (tvPowerDiagramSort, when built) sorts by MPVO without starting a
/// background lifting, which would only take a core from the frame; unless
/// `input` is given and has stored spheres (then the power sort uses them).
void sortWithoutLifting(tvProjectedTetrahedraMapper* mapper, vtkDataSet* input);

/// Renders the turntable (moving frames within the budget, then the still
/// frame at full resolution, written to `out`); returns its JSON figures and
/// appends its text summary.
tvcli::json renderLod(const LodOptions& o, const LodRender& r, std::ostringstream& text);
} // namespace tvrender
