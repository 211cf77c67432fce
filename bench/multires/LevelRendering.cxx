// tetviz_bench_multires: the levels' rendering (LevelRendering.h).
#include "LevelRendering.h"

#include "tvPowerDiagramSort.h"
#include "tvProjectedTetrahedraMapper.h"
#include "tvTestCamera.h"

#include <vtkCamera.h>
#include <vtkCellCenterDepthSort.h>
#include <vtkColorTransferFunction.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkProjectedTetrahedraMapper.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace multiresbench
{
double now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : (v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]));
}

vtkSmartPointer<vtkVolumeProperty> makeProperty(const double r[2], double diag)
{
  vtkNew<vtkColorTransferFunction> c;
  vtkNew<vtkPiecewiseFunction> o;
  const double w = r[1] - r[0];
  const double nodes[][5] = { { 0.0, 0.05, 0.2, 0.9, 0.0 }, { 0.2, 0.2, 0.9, 0.6, 0.3 }, { 0.3, 0.3, 0.9, 0.5, 0.05 },
    { 0.55, 1.0, 0.95, 0.8, 0.6 }, { 1.0, 0.9, 0.15, 0.05, 0.9 } };
  for (const auto& n : nodes)
  {
    c->AddRGBPoint(r[0] + n[0] * w, n[1], n[2], n[3]);
    o->AddPoint(r[0] + n[0] * w, n[4]);
  }
  return tvtest::linearProperty(c, o, diag / 40);
}

void frameCamera(vtkCamera* cam, const double b[6])
{
  tvtest::frameBounds(cam, b, 30, 20, 1.2);
}

double renderTetViz(vtkUnstructuredGrid* g, vtkVolumeProperty* p, vtkCamera* cam, int size, int repeat,
  double* first, TetVizFrame* figures)
{
  vtkNew<tvProjectedTetrahedraMapper> m;
  vtkNew<tvPowerDiagramSort> sort;
  sort->SetMethod(tvPowerDiagramSort::MPVO);
  sort->BackgroundLiftingOff();
  m->SetVisibilitySort(sort);
  // every timed frame projects (as with a moving camera, and as VTK's mapper
  // does), not the last frame's projection of the same view reused
  m->ReuseProjectionOff();
  m->SetInputData(g);
  vtkNew<vtkVolume> vol;
  vol->SetMapper(m);
  vol->SetProperty(p);
  vtkNew<vtkImageData> img;
  double t0 = now();
  m->RenderToImage(cam, vol, size, size, img);
  if (first)
    *first = now() - t0;
  std::vector<double> t;
  for (int k = 0; k < repeat; ++k)
  {
    t0 = now();
    m->RenderToImage(cam, vol, size, size, img);
    t.push_back(now() - t0);
  }
  if (figures)
  {
    figures->fragments = m->GetLastNumberOfFragments();
    figures->sortSeconds = m->GetLastSortTime();
    figures->tileSeconds = m->GetLastTileTime();
  }
  return median(t);
}

double renderVtk(vtkUnstructuredGrid* g, vtkVolumeProperty* p, vtkCamera* cam, int size, int repeat)
{
  vtkNew<vtkRenderWindow> win;
  win->SetSize(size, size);
  win->SetMultiSamples(0);
  win->OffScreenRenderingOn();
  vtkNew<vtkRenderer> ren;
  win->AddRenderer(ren);
  vtkNew<vtkProjectedTetrahedraMapper> m;
  vtkNew<vtkCellCenterDepthSort> sort;
  m->SetVisibilitySort(sort);
  m->SetInputData(g);
  vtkNew<vtkVolume> vol;
  vol->SetMapper(m);
  vol->SetProperty(p);
  ren->AddVolume(vol);
  ren->GetActiveCamera()->DeepCopy(cam);
  ren->ResetCameraClippingRange();
  win->Render(); // builds the mapper's structures
  std::vector<double> t;
  for (int k = 0; k < repeat; ++k)
  {
    const double t0 = now();
    win->Render();
    t.push_back(now() - t0);
  }
  return median(t);
}
} // namespace multiresbench
