// tetviz render MODEL --lod-budget SECONDS [--lod-frames N]: interactive
// rendering with levels of detail (thesis 6.1), as a turntable: N moving
// frames (the camera turns 360/N degrees a frame), each the finest level of
// the model that tvMultiresLevelOfDetail expects to render within the budget
// (the cost of tets and pixel fragments calibrated from the frames rendered
// so far, with a safety factor: tetviz::FrameBudget; each candidate level's
// fragments estimated in the next frame's view before it is chosen), then the
// still frame at full resolution (--lod-still-error, default 0) from the view
// of frame 0 (where the turntable stops), written to -o. The frame times are measured with the steady clock around
// RenderToImage; the extraction of each level is timed apart.
#include "cmd_render_lod.h"

#include "tvMultiresExtract.h"
#include "tvMultiresLevelOfDetail.h"
#include "tvMultiresModelReader.h"
#include "tvProjectedTetrahedraMapper.h"
#if __has_include("tvPowerDiagramSort.h")
#include "tvPowerDiagramSort.h"
#define TVRENDER_HAVE_POWER_SORT 1
#endif

#include <vtkCamera.h>
#include <vtkCellData.h>
#include <vtkImageData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

namespace tvrender
{
namespace
{
double since(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

bool endsWith(const std::string& s, const std::string& e)
{
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}

std::string frameFile(const std::string& out, int k)
{
  char num[16];
  std::snprintf(num, sizeof num, "-%03d", k);
  const auto dot = out.rfind('.');
  const auto slash = out.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
    return out + num;
  return out.substr(0, dot) + num + out.substr(dot);
}
} // namespace

void addLodOptions(CLI::App& app, LodOptions& o)
{
  app.add_option("--lod-budget", o.budget,
    "levels of detail: IN is a multiresolution model (tetviz multires build: .vtu or .tvstream); render a turntable "
    "whose moving frames each use the finest level expected to render within SECONDS, then the full resolution "
    "(the still frame, -o)");
  app.add_option("--lod-frames", o.frames, "moving frames of the turntable (default 36: 10 degrees a frame)")
    ->check(CLI::Range(1, 100000));
  app.add_option("--lod-still-error", o.stillError, "accuracy of the still frame, percent (default 0: full resolution)")
    ->check(CLI::Range(0.0, 100.0));
  app.add_option("--lod-initial-tets", o.initialTets, "tets of the first moving frame, before any calibration (default 20000)")
    ->check(CLI::Range(1LL, 1LL << 40));
  app.add_flag("--lod-write-frames", o.writeFrames, "also write every moving frame as OUT-NNN.png");
}

vtkSmartPointer<vtkUnstructuredGrid> readModel(const tvcli::ReadOptions& read)
{
  vtkSmartPointer<vtkUnstructuredGrid> model;
  if (endsWith(read.file, ".tvstream"))
  {
    struct stat s;
    if (::stat(read.file.c_str(), &s) != 0)
      throw tvcli::Failure{ "no such file: " + read.file, 3 };
    vtkNew<tvMultiresModelReader> r;
    r->SetFileName(read.file.c_str());
    try
    {
      tvcli::run(r, "read stream");
    }
    catch (tvcli::Failure& f)
    {
      f.code = 2;
      throw;
    }
    model = vtkSmartPointer<vtkUnstructuredGrid>::New();
    model->ShallowCopy(r->GetOutput());
  }
  else
    model = vtkUnstructuredGrid::SafeDownCast(tvcli::read(read));
  if (!model || !model->GetCellData()->GetArray("tvCreatedBy"))
    throw tvcli::Failure{ read.file + " is not a multiresolution model (make one with tetviz multires build); "
                                      "--lod-budget renders levels of detail of a model",
      2 };
  return model;
}

void sortWithoutLifting(tvProjectedTetrahedraMapper* mapper, vtkDataSet* input)
{
#ifdef TVRENDER_HAVE_POWER_SORT
  auto* sort = tvPowerDiagramSort::SafeDownCast(mapper->GetVisibilitySort());
  if (sort && !(input && input->GetCellData()->GetArray(sort->GetSphereArrayName())))
  {
    sort->SetMethodToMPVO();
    sort->BackgroundLiftingOff();
  }
#else
  (void)mapper;
  (void)input;
#endif
}

tvcli::json renderLod(const LodOptions& o, const LodRender& r, std::ostringstream& text)
{
  if (!(o.budget > 0))
    throw tvcli::Failure{ "--lod-budget must be a positive number of seconds", 2 };
  vtkNew<tvMultiresExtract> extract;
  extract->SetInputData(r.model);
  vtkNew<tvMultiresLevelOfDetail> lod;
  lod->SetExtract(extract);
  lod->SetFrameBudget(o.budget);
  lod->SetStillError(o.stillError);
  lod->SetInitialNumberOfTets(static_cast<vtkIdType>(o.initialTets));
  vtkNew<tvProjectedTetrahedraMapper> mapper;
  r.configure(mapper);
  // Each level is a new mesh: a lifting started for it would be stopped by
  // the next one.
  sortWithoutLifting(mapper, nullptr);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(r.property);
  vtkNew<vtkCamera> camera;
  lod->SetCamera(camera); // the next frame's view: the level's fragments are estimated in it
  lod->SetViewSize(r.width, r.height);
  vtkNew<vtkImageData> image;
  vtkNew<vtkUnstructuredGrid> level; // the mapper's input: a copy, so a new level is a new mesh for its caches
  vtkMTimeType levelTime = 0;

  tvcli::json frames = tvcli::json::array();
  std::vector<double> moving;
  int over = 0;
  auto renderFrame = [&](int k, bool isMoving) {
    // Frame k turns the view by 360 k / frames degrees; the still frame is
    // where the turntable stops: the view of frame 0 again, exactly.
    const double azimuth = isMoving ? 360.0 * k / o.frames : 0.0;
    camera->DeepCopy(r.camera);
    if (azimuth != 0.0)
    {
      camera->Azimuth(azimuth);
      camera->OrthogonalizeViewUp();
    }
    const auto t0 = std::chrono::steady_clock::now();
    vtkUnstructuredGrid* selected = lod->SelectLevel(isMoving);
    const double extractSeconds = since(t0);
    // before this frame calibrates: from the view's estimate when the calibration uses it
    const double predicted = lod->GetLastPredictedSeconds() > 0 ? lod->GetLastPredictedSeconds()
                                                                 : lod->GetPredictedSeconds(lod->GetLastNumberOfTets());
    if (!selected)
      throw tvcli::Failure{ "level-of-detail extraction failed (see the message above)", 4 };
    if (selected->GetMTime() != levelTime)
    {
      level->ShallowCopy(selected); // a new level (the same one again keeps the mapper's caches)
      levelTime = selected->GetMTime();
    }
    mapper->SetInputData(level);
    const auto t1 = std::chrono::steady_clock::now();
    if (!mapper->RenderToImage(camera, volume, r.width, r.height, image))
      throw tvcli::Failure{ "render failed (see the message above)", 4 };
    const double seconds = since(t1);
    lod->RecordFrame(seconds, static_cast<double>(mapper->GetLastNumberOfFragments()));
    tvcli::json f;
    f["frame"] = k;
    f["moving"] = isMoving;
    f["azimuth"] = azimuth;
    f["max_tets"] = lod->GetLastMaximumNumberOfTets();
    f["tets"] = lod->GetLastNumberOfTets();
    f["error_percent"] = lod->GetLastError();
    f["seconds_extract"] = extractSeconds;
    f["seconds_render"] = seconds;
    f["seconds_per_tet"] = lod->GetSecondsPerTet();
    f["fragments"] = mapper->GetLastNumberOfFragments();
    f["predicted_seconds"] = predicted;
    f["estimated_fragments"] = lod->GetLastEstimatedFragments();
    f["extractions"] = lod->GetLastNumberOfExtractions();
    frames.push_back(f);
    if (isMoving)
    {
      moving.push_back(seconds);
      over += seconds > o.budget ? 1 : 0;
      if (o.writeFrames)
        r.writePng(image, frameFile(r.out, k));
    }
  };
  for (int k = 0; k < o.frames; ++k)
    renderFrame(k, true);
  renderFrame(o.frames, false);
  r.writePng(image, r.out);

  tvcli::json j;
  j["budget_seconds"] = o.budget;
  j["moving_frames"] = o.frames;
  j["frames_over_budget"] = over;
  std::vector<double> sorted = moving;
  std::sort(sorted.begin(), sorted.end());
  const double med = sorted.empty() ? 0.0 : sorted[sorted.size() / 2];
  j["median_moving_seconds"] = med;
  j["still_tets"] = frames.back()["tets"];
  j["still_seconds"] = frames.back()["seconds_render"];
  j["still_error_percent"] = o.stillError;
  j["frames"] = frames;
  const auto& first = frames.front();
  const auto& lastMoving = frames[frames.size() - 2];
  text << "levels of detail: budget " << o.budget << " s, " << o.frames << " moving frames: first "
       << tvcli::humanCount(first["tets"].get<long long>()) << " tetrahedra (" << first["seconds_render"].get<double>()
       << " s), last " << tvcli::humanCount(lastMoving["tets"].get<long long>()) << " tetrahedra at "
       << lastMoving["error_percent"].get<double>() << " % (" << lastMoving["seconds_render"].get<double>()
       << " s); median " << med << " s, " << over << " over the budget; still frame "
       << tvcli::humanCount(frames.back()["tets"].get<long long>()) << " tetrahedra in "
       << frames.back()["seconds_render"].get<double>() << " s\n";
  return j;
}
} // namespace tvrender
