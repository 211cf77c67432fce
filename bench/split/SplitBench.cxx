// tetviz_bench_split: isosurfaces inside the volume and discontinuous transfer
// functions (issue 6), the thesis's Table 4.1 and its DTF experiment (4.3.2).
//
//   tetviz_bench_split [--data c60|bucky|FILE] [--size 512] [--repeat 3]
//                      [--values 0.15,0.27,0.30] [--no-reference] [--json FILE]
//
// Table 4.1 (BuckyBall 32^3, one isosurface per row at a fraction of the
// normalized scalar range, inside a volume): isosurface size (triangles of
// the facets inside the crossed tetrahedra), tetrahedra rendered (the drawn
// ones, each crossed tetrahedron counted as its pieces), the splitting
// overhead (pieces - crossed tetrahedra), the overhead factor (rendered /
// drawn without splitting), the time of the trivial rendering (no split,
// facet composited behind its tetrahedron, as the thesis's "drawn before"),
// of the correct one (split on the fly), and trivial time x overhead factor
// (the thesis's target: correct <= trivial x overhead). Then the DTF case: a
// function with two jumps and a surface, the tetrahedra split and the time
// against plain rendering of its base function. Every image is compared with
// tvReferenceVolumeRenderer's (RMSE on the 8-bit RGBA, in 1/255) unless
// --no-reference.
//
// Times: tvProjectedTetrahedraMapper::GetLastRenderTime (the kernel's frame
// without the visibility sort, which is the same in every row: the centroid
// sort with the default k-buffer), RenderToImage (no window), one untimed
// run, then the median of --repeat; the configurations compared in a row
// (trivial and correct) are timed interleaved, a frame of each in turn, so
// that a change in the machine's load hits both alike. The DTF case also
// times the vertex-colour mode (thesis 4.3) without and with the C1
// splitting of every tetrahedron of colour error Q > 0. The real shared/data/Bucky.raw is a
// linear ramp, not the C60 density (see its README and Data/README.md), so
// the default dataset is the embedded analytic C60 field Data/c60.vti on the
// same 32^3 grid; --data bucky uses the real file anyway.
#include "tvDatasetReader.h"
#include "tvDiscontinuousTransferFunction.h"
#include "tvProjectedTetrahedraMapper.h"
#include "tvReferenceVolumeRenderer.h"
#include "tvTestCamera.h"
#include "tvTetrahedralize.h"

#include <vtkCamera.h>
#include <vtkCellCenterDepthSort.h>
#include <vtkColorTransferFunction.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <vector>

namespace
{
using json = nlohmann::json;

bool exists(const std::string& p)
{
  struct stat st;
  return ::stat(p.c_str(), &st) == 0;
}

std::string dataFile(const std::string& name)
{
  if (name == "c60")
  {
    const char* e = std::getenv("TETVIZ_EMBEDDED_DATA");
    return std::string(e ? e : TETVIZ_EMBEDDED_DATA_DIR) + "/c60.vti";
  }
  if (name == "bucky")
  {
    const char* d = std::getenv("TETVIZ_DATA");
    return std::string(d ? d : TETVIZ_DEFAULT_DATA_DIR) + "/Bucky.raw";
  }
  return name;
}

double rmse(vtkImageData* a, vtkImageData* b)
{
  auto* qa = vtkUnsignedCharArray::SafeDownCast(a->GetPointData()->GetArray("RGBA8"));
  auto* qb = vtkUnsignedCharArray::SafeDownCast(b->GetPointData()->GetArray("RGBA8"));
  double s = 0;
  for (vtkIdType k = 0; k < qa->GetNumberOfValues(); ++k)
  {
    const double e = double(qa->GetValue(k)) - double(qb->GetValue(k));
    s += e * e;
  }
  return std::sqrt(s / qa->GetNumberOfValues());
}

struct Frame
{
  double ms = 0;
  vtkIdType drawn = 0, crossed = 0, pieces = 0, triangles = 0, c1Split = 0;
  double rmse = -1;
};

/// One configuration of the mapper to time.
struct Config
{
  tvDiscontinuousTransferFunction* dtf = nullptr;
  int mode = tvProjectedTetrahedraMapper::SPLIT;
  double c1Threshold = -1.0;
};

struct Bench
{
  vtkUnstructuredGrid* grid;
  vtkCamera* camera;
  vtkVolumeProperty* property;
  int size;
  int repeat;
  bool reference;

  /// Times the configurations interleaved (one frame of each in turn,
  /// --repeat rounds, after one untimed frame of each), so that a change of
  /// the machine's load hits every configuration alike; medians.
  std::vector<Frame> run(const std::vector<Config>& configs)
  {
    const std::size_t n = configs.size();
    std::vector<vtkSmartPointer<tvProjectedTetrahedraMapper>> mappers(n);
    std::vector<vtkSmartPointer<vtkVolume>> vols(n);
    std::vector<vtkSmartPointer<vtkImageData>> imgs(n);
    std::vector<vtkSmartPointer<vtkCellCenterDepthSort>> sorts(n);
    for (std::size_t c = 0; c < n; ++c)
    {
      mappers[c] = vtkSmartPointer<tvProjectedTetrahedraMapper>::New();
      mappers[c]->SetInputData(this->grid);
      sorts[c] = vtkSmartPointer<vtkCellCenterDepthSort>::New();
      mappers[c]->SetVisibilitySort(sorts[c]);
      mappers[c]->SetDiscontinuousTransferFunction(configs[c].dtf);
      mappers[c]->SetDiscontinuityRendering(configs[c].mode);
      mappers[c]->SetC1Threshold(configs[c].c1Threshold);
      vols[c] = vtkSmartPointer<vtkVolume>::New();
      vols[c]->SetMapper(mappers[c]);
      vols[c]->SetProperty(this->property);
      imgs[c] = vtkSmartPointer<vtkImageData>::New();
      mappers[c]->RenderToImage(this->camera, vols[c], this->size, this->size, imgs[c]); // untimed
    }
    std::vector<std::vector<double>> t(n);
    for (int r = 0; r < this->repeat; ++r)
    {
      for (std::size_t c = 0; c < n; ++c)
      {
        mappers[c]->RenderToImage(this->camera, vols[c], this->size, this->size, imgs[c]);
        t[c].push_back(1000 * mappers[c]->GetLastRenderTime());
      }
    }
    std::vector<Frame> frames(n);
    for (std::size_t c = 0; c < n; ++c)
    {
      std::sort(t[c].begin(), t[c].end());
      Frame& f = frames[c];
      f.ms = t[c][t[c].size() / 2];
      tvProjectedTetrahedraMapper* m = mappers[c];
      f.drawn = m->GetLastNumberOfTetrahedraDrawn();
      f.crossed = m->GetLastNumberOfTetrahedraCrossed();
      f.pieces = m->GetLastNumberOfSplitPieces();
      f.triangles = m->GetLastNumberOfIsosurfaceTriangles();
      f.c1Split = m->GetLastNumberOfC1Split();
      if (this->reference)
      {
        // One reference per distinct DTF (the mode does not change it).
        std::size_t same = c;
        for (std::size_t k = 0; k < c; ++k)
        {
          if (configs[k].dtf == configs[c].dtf)
          {
            same = k;
            break;
          }
        }
        if (same == c)
        {
          vtkNew<tvReferenceVolumeRenderer> ref;
          ref->SetInputData(this->grid);
          ref->SetCamera(this->camera);
          ref->SetVolumeProperty(this->property);
          ref->SetDiscontinuousTransferFunction(configs[c].dtf);
          ref->SetSize(this->size, this->size);
          ref->Update();
          this->refs.push_back(ref->GetOutput());
          this->refIndex.push_back(c);
        }
        for (std::size_t k = 0; k < this->refIndex.size(); ++k)
        {
          if (configs[this->refIndex[k]].dtf == configs[c].dtf)
          {
            f.rmse = rmse(imgs[c], this->refs[k]);
          }
        }
      }
    }
    this->refs.clear();
    this->refIndex.clear();
    return frames;
  }

  std::vector<vtkSmartPointer<vtkImageData>> refs;
  std::vector<std::size_t> refIndex;
};

std::string fmt(double v, int prec)
{
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}
} // namespace

int main(int argc, char** argv)
{
  CLI::App app{ "tetviz_bench_split: isosurfaces in the volume and DTFs (thesis Table 4.1, 4.3.2)" };
  std::string data = "c60", jsonFile;
  int size = 512, repeat = 3;
  std::vector<double> values{ 0.15, 0.27, 0.30 };
  bool noReference = false;
  app.add_option("--data", data, "c60 (default: Data/c60.vti), bucky (shared/data/Bucky.raw) or a file");
  app.add_option("--size", size, "image size (square, default 512)");
  app.add_option("--repeat", repeat, "timed frames per row (median, default 3)");
  app.add_option("--values", values, "isovalues as fractions of the scalar range")->delimiter(',');
  app.add_flag("--no-reference", noReference, "skip the reference images (no RMSE)");
  app.add_option("--json", jsonFile, "write the figures as JSON");
  CLI11_PARSE(app, argc, argv);

  const std::string file = dataFile(data);
  if (!exists(file))
  {
    std::fprintf(stderr, "dataset not found: %s\n", file.c_str());
    return 3;
  }
  vtkNew<tvDatasetReader> reader;
  reader->SetFileName(file.c_str());
  vtkNew<tvTetrahedralize> tet;
  tet->SetInputConnection(reader->GetOutputPort());
  tet->SetTetsPerHex(6);
  tet->Update();
  vtkUnstructuredGrid* grid = tet->GetOutput();
  double range[2];
  grid->GetPointData()->GetScalars()->GetRange(range);
  double b[6];
  grid->GetBounds(b);
  const double diag =
    std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) + (b[5] - b[4]) * (b[5] - b[4]));
  const double lo = range[0], w = range[1] - range[0];

  // The volume: a low-opacity ramp; the camera: the tests' view of C60.
  vtkNew<vtkVolumeProperty> property;
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(lo, 0.1, 0.2, 0.8);
  color->AddRGBPoint(lo + 0.4 * w, 0.3, 0.8, 0.5);
  color->AddRGBPoint(lo + w, 0.9, 0.3, 0.1);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(lo, 0.0);
  opacity->AddPoint(lo + 0.15 * w, 0.05);
  opacity->AddPoint(lo + 0.5 * w, 0.4);
  opacity->AddPoint(lo + w, 0.8);
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(diag / 25);
  vtkNew<vtkCamera> camera;
  tvtest::frameBounds(camera, b, 20, 35, 1.2);
  Bench bench{ grid, camera, property, size, std::max(1, repeat), !noReference };

  json j;
  j["dataset"] = file;
  j["tets"] = grid->GetNumberOfCells();
  j["size"] = size;
  j["repeat"] = repeat;
  std::printf("tetviz_bench_split: %s, %lld tetrahedra, %dx%d, median of %d frames (render time, centroid sort "
              "excluded)\n\n",
    file.c_str(), static_cast<long long>(grid->GetNumberOfCells()), size, size, repeat);
  std::printf("Table 4.1: one isosurface (opacity 0.6, shaded) inside the volume\n");
  std::printf("%6s %10s %12s %10s %9s %11s %11s %13s %12s %12s\n", "thr", "iso tris", "tets rendered", "overhead",
    "factor", "trivial ms", "correct ms", "trivial x f", "rmse trivial", "rmse split");
  const Frame plain = bench.run({ Config{} })[0];
  json rows = json::array();
  // What the bench checks (a mismatch prints FAILED and exits 1): every
  // isosurface has triangles and splits tetrahedra into at least as many
  // pieces, and with the reference the split (correct) images are within
  // RMSE 1/255 of it.
  int failures = 0;
  auto check = [&failures](bool ok, const std::string& what) {
    if (!ok)
    {
      std::printf("FAILED: %s\n", what.c_str());
      ++failures;
    }
  };
  for (double v : values)
  {
    vtkNew<tvDiscontinuousTransferFunction> dtf;
    dtf->AddIsosurface(lo + v * w, 0.95, 0.85, 0.3, 0.6);
    dtf->ShadingOn();
    const std::vector<Frame> fr = bench.run({ Config{ dtf, tvProjectedTetrahedraMapper::TRIVIAL_FACET_BEHIND },
      Config{ dtf, tvProjectedTetrahedraMapper::SPLIT } });
    const Frame& trivial = fr[0];
    const Frame& correct = fr[1];
    const vtkIdType rendered = correct.drawn - correct.crossed + correct.pieces;
    const vtkIdType overhead = correct.pieces - correct.crossed;
    const double factor = double(rendered) / double(correct.drawn);
    std::printf("%6.2f %10lld %12lld %10lld %9.2f %11.1f %11.1f %13.1f %12s %12s\n", v,
      static_cast<long long>(correct.triangles), static_cast<long long>(rendered), static_cast<long long>(overhead),
      factor, trivial.ms, correct.ms, trivial.ms * factor, trivial.rmse < 0 ? "-" : fmt(trivial.rmse, 3).c_str(),
      correct.rmse < 0 ? "-" : fmt(correct.rmse, 3).c_str());
    check(correct.triangles > 0 && correct.crossed > 0 && correct.pieces >= correct.crossed,
      "isosurface at " + fmt(v, 2) + ": " + std::to_string(correct.triangles) + " triangles, " +
        std::to_string(correct.crossed) + " tetrahedra crossed, " + std::to_string(correct.pieces) + " pieces");
    check(correct.rmse <= 1.0, "split image at " + fmt(v, 2) + " off the reference: RMSE " + fmt(correct.rmse, 3));
    rows.push_back({ { "threshold", v }, { "isovalue", lo + v * w }, { "isosurface_triangles", correct.triangles },
      { "tets_drawn", correct.drawn }, { "tets_crossed", correct.crossed }, { "pieces", correct.pieces },
      { "tets_rendered", rendered }, { "overhead", overhead }, { "overhead_factor", factor },
      { "trivial_ms", trivial.ms }, { "correct_ms", correct.ms }, { "trivial_x_factor_ms", trivial.ms * factor },
      { "rmse_trivial", trivial.rmse }, { "rmse_correct", correct.rmse } });
  }
  j["table_4_1"] = rows;
  std::printf("(plain rendering without isosurface: %.1f ms, %lld tets drawn)\n\n", plain.ms,
    static_cast<long long>(plain.drawn));

  // DTF (thesis 4.3.2): two jumps, a surface on the second, no split of C1.
  vtkNew<tvDiscontinuousTransferFunction> dtf;
  {
    const double l1[4] = { 0.1, 0.3, 0.9, 0.02 }, r1[4] = { 1.0, 0.8, 0.1, 0.6 };
    dtf->AddJump(lo + 0.2 * w, l1, r1);
    const double l2[4] = { 0.9, 0.5, 0.1, 0.9 }, v2[4] = { 1.0, 1.0, 1.0, 0.5 }, r2[4] = { 0.2, 0.9, 0.3, 0.05 };
    dtf->AddDiscontinuity(lo + 0.45 * w, l2, v2, r2);
  }
  const std::vector<Frame> fd = bench.run({ Config{ dtf, tvProjectedTetrahedraMapper::TRIVIAL_FACET_BEHIND },
    Config{ dtf, tvProjectedTetrahedraMapper::SPLIT }, Config{}, Config{ dtf, tvProjectedTetrahedraMapper::VERTEX_COLORS },
    Config{ dtf, tvProjectedTetrahedraMapper::VERTEX_COLORS, 0.0 } });
  const Frame& dtfTrivial = fd[0];
  const Frame& dtfSplit = fd[1];
  const Frame& base = fd[2];
  const Frame& vertex = fd[3];
  const Frame& vertexC1 = fd[4];
  std::printf("DTF with two jumps (0.20, 0.45 of the range; a surface on the second):\n");
  std::printf("  %lld of %lld drawn tetrahedra contain a discontinuity -> %lld pieces: %lld tetrahedra rendered "
              "(factor %.2f)\n",
    static_cast<long long>(dtfSplit.crossed), static_cast<long long>(dtfSplit.drawn),
    static_cast<long long>(dtfSplit.pieces),
    static_cast<long long>(dtfSplit.drawn - dtfSplit.crossed + dtfSplit.pieces),
    double(dtfSplit.drawn - dtfSplit.crossed + dtfSplit.pieces) / double(dtfSplit.drawn));
  std::printf("  plain rendering (base function only) %.1f ms; DTF at the vertices (trivial) %.1f ms, rmse %s; "
              "split %.1f ms (x%.2f of plain), rmse %s\n",
    base.ms, dtfTrivial.ms, dtfTrivial.rmse < 0 ? "-" : fmt(dtfTrivial.rmse, 3).c_str(), dtfSplit.ms,
    dtfSplit.ms / base.ms, dtfSplit.rmse < 0 ? "-" : fmt(dtfSplit.rmse, 3).c_str());
  std::printf("  vertex colours (thesis 4.3, split at the jumps): %.1f ms, rmse %s; with the %lld tetrahedra of "
              "colour error Q > 0 also split at their worst C1 breakpoint: %.1f ms, rmse %s\n",
    vertex.ms, vertex.rmse < 0 ? "-" : fmt(vertex.rmse, 3).c_str(), static_cast<long long>(vertexC1.c1Split),
    vertexC1.ms, vertexC1.rmse < 0 ? "-" : fmt(vertexC1.rmse, 3).c_str());
  check(dtfSplit.crossed > 0 && dtfSplit.pieces >= dtfSplit.crossed,
    "DTF: " + std::to_string(dtfSplit.crossed) + " tetrahedra crossed, " + std::to_string(dtfSplit.pieces) + " pieces");
  check(dtfSplit.rmse <= 1.0, "DTF split image off the reference: RMSE " + fmt(dtfSplit.rmse, 3));
  check(vertexC1.rmse <= vertex.rmse, "C1 splitting made the vertex-colour image worse: RMSE " +
      fmt(vertexC1.rmse, 3) + " > " + fmt(vertex.rmse, 3));
  j["dtf"] = { { "tets_drawn", dtfSplit.drawn }, { "tets_crossed", dtfSplit.crossed }, { "pieces", dtfSplit.pieces },
    { "plain_ms", base.ms }, { "trivial_ms", dtfTrivial.ms }, { "split_ms", dtfSplit.ms },
    { "rmse_trivial", dtfTrivial.rmse }, { "rmse_split", dtfSplit.rmse }, { "vertex_colors_ms", vertex.ms },
    { "rmse_vertex_colors", vertex.rmse }, { "c1_split", vertexC1.c1Split }, { "vertex_colors_c1_ms", vertexC1.ms },
    { "rmse_vertex_colors_c1", vertexC1.rmse } };
  if (!jsonFile.empty())
  {
    std::ofstream(jsonFile) << j.dump(2) << "\n";
  }
  std::printf("%s\n", failures ? "split bench: FAILED" : "split bench: every check passed");
  return failures ? 1 : 0;
}
