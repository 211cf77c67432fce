#include "tvPowerDiagramSort.h"

#include "tvSortInternal.h"

#include "tetviz/sort/VisibilitySort.h"

#include <vtkCamera.h>
#include <vtkDoubleArray.h>
#include <vtkIdTypeArray.h>
#include <vtkMatrix4x4.h>
#include <vtkObjectFactory.h>
#include <vtkTimerLog.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <numeric>
#include <thread>

vtkStandardNewMacro(tvPowerDiagramSort);

namespace
{
/// A lifting on a thread of its own, on a copy of the mesh. Shared with the
/// thread (it holds a reference), so nothing it touches can dangle.
struct LiftingJob
{
  tetviz::TetMesh mesh;
  tetviz::LiftingOptions options;
  std::atomic<bool> cancel{ false };
  std::mutex mutex;
  std::condition_variable finished;
  bool done = false;     // guarded by mutex
  bool aborted = false;  // guarded by mutex
  std::string error;     // guarded by mutex
  std::vector<std::string> warnings; // guarded by mutex
  tetviz::LiftingResult result;      // guarded by mutex
};
} // namespace

struct tvPowerDiagramSort::Internals
{
  // What the preparation was made for.
  vtkDataSet* Input = nullptr;
  vtkMTimeType InputTime = 0;
  int Method = -1;
  std::string SphereName;
  bool NonConvex = true;
  double TimeLimit = 0.0;
  bool Ok = false;

  bool HavePower = false;
  tetviz::PowerSort Power;
  std::vector<double> Spheres;
  vtkSmartPointer<vtkDoubleArray> SphereArray;
  bool HaveMPVO = false;
  tetviz::MPVOSort Mpvo;

  int Projectivity = 0, Global = 0;
  bool Certified = false, Delaunay = false, Stored = false;
  std::string Message;
  double LiftingSeconds = 0.0;

  int LastMethod = POWER;
  vtkIdType Cycles = 0;
  double SortSeconds = 0.0;
  std::vector<tetviz::Id> Order;
  std::vector<vtkIdType> OrderIds;
  vtkIdType Position = 0;
  vtkNew<vtkIdTypeArray> Cells;

  std::shared_ptr<LiftingJob> Background;
  std::thread Thread;
  bool JustStarted = false; // the traversal that started it stays MPVO

  /// Stops (Monitor abort) and joins the background lifting, if any.
  void stopBackground()
  {
    if (this->Background)
      this->Background->cancel = true;
    if (this->Thread.joinable())
      this->Thread.join();
    this->Background = nullptr;
  }

  void start(std::shared_ptr<LiftingJob> bg)
  {
    this->Background = bg;
    this->Thread = std::thread([bg]() {
      tetviz::Monitor monitor;
      monitor.abort = [bg]() { return bg->cancel.load(); };
      monitor.log = [bg](tetviz::LogLevel level, const std::string& text) {
        if (level >= tetviz::LogLevel::Warning)
        {
          std::lock_guard<std::mutex> lock(bg->mutex);
          bg->warnings.push_back(text);
        }
      };
      tetviz::LiftingResult L;
      std::string error;
      bool aborted = false;
      try
      {
        L = tetviz::computeLifting(bg->mesh.view(), bg->options, monitor);
      }
      catch (const tetviz::Aborted&)
      {
        aborted = true;
      }
      catch (const std::exception& e)
      {
        error = e.what();
      }
      {
        std::lock_guard<std::mutex> lock(bg->mutex);
        bg->result = std::move(L);
        bg->error = error;
        bg->aborted = aborted;
        bg->done = true;
      }
      bg->finished.notify_all();
    });
  }

  ~Internals() { this->stopBackground(); }

  void reset()
  {
    this->stopBackground();
    this->Ok = false;
    this->HavePower = this->HaveMPVO = false;
    this->Power = tetviz::PowerSort();
    this->Mpvo = tetviz::MPVOSort();
    this->Spheres.clear();
    this->SphereArray = nullptr;
    this->Projectivity = this->Global = 0;
    this->Certified = this->Delaunay = this->Stored = false;
    this->Message.clear();
    this->LiftingSeconds = 0.0;
  }
};

tvPowerDiagramSort::tvPowerDiagramSort()
  : Internal(new Internals)
{
  this->SetSphereArrayName(tvSort::kSphereArray);
}

tvPowerDiagramSort::~tvPowerDiagramSort()
{
  this->SetSphereArrayName(nullptr);
}

bool tvPowerDiagramSort::Prepare()
{
  Internals& I = *this->Internal;
  vtkDataSet* input = this->Input;
  const std::string sphereName = this->SphereArrayName ? this->SphereArrayName : "";
  if (I.Input == input && input && I.InputTime >= input->GetMTime() && I.Method == this->Method &&
    I.SphereName == sphereName && I.NonConvex == this->NonConvex && I.TimeLimit == this->TimeLimit)
  {
    return I.Ok;
  }
  I.reset();
  I.Input = input;
  I.InputTime = input ? input->GetMTime() : 0;
  I.Method = this->Method;
  I.SphereName = sphereName;
  I.NonConvex = this->NonConvex;
  I.TimeLimit = this->TimeLimit;
  if (!input)
  {
    vtkErrorMacro("no input");
    return false;
  }
  vtkUnstructuredGrid* grid = vtkUnstructuredGrid::SafeDownCast(input);
  if (!grid)
  {
    vtkErrorMacro(<< "input must be a vtkUnstructuredGrid of tetrahedra, got " << input->GetClassName());
    return false;
  }
  // A stand-in algorithm is not available (a visibility sort is no
  // vtkAlgorithm): report through this object.
  tetviz::Monitor monitor;
  monitor.log = [this](tetviz::LogLevel level, const std::string& text) {
    if (level >= tetviz::LogLevel::Warning)
    {
      vtkWarningMacro(<< text);
    }
    else
    {
      vtkDebugMacro(<< text);
    }
  };
  try
  {
    tvKernelBridge::MeshBridge bridge;
    tvKernelBridge::makeMeshView(grid, nullptr, 0, bridge);
    if (!bridge.allTets())
      throw tetviz::Error(tvKernelBridge::describeNonTetCells(grid, bridge.nonTetCells) +
        "; visibility sorting needs tetrahedra only (run tvTetrahedralize first)");
    bool needMPVO = this->Method == MPVO;
    if (this->Method != MPVO)
    {
      if (!sphereName.empty() && tvSort::storedSpheres(grid, sphereName.c_str(), I.Spheres))
      {
        I.Stored = true;
        int codes[3];
        if (tvSort::storedStatus(grid, codes, &I.Message))
        {
          I.Projectivity = codes[0];
          I.Global = codes[1];
          I.Certified = codes[2] != 0;
        }
        else
        {
          I.Message = "stored spheres (" + sphereName + ")";
        }
      }
      else if (this->Method == AUTO && this->BackgroundLifting)
      {
        // MPVO now, the lifting on its own thread (taken by InitTraversal).
        auto bg = std::make_shared<LiftingJob>();
        bg->options.nonConvex = this->NonConvex;
        bg->options.timeLimit = this->TimeLimit;
        tvSort::gridOrigin(grid, bg->options.grid);
        const tetviz::MeshView& v = bridge.view;
        bg->mesh.points.resize(static_cast<size_t>(3 * v.numberOfPoints()));
        for (tetviz::Id p = 0; p < v.numberOfPoints(); ++p)
        {
          const std::array<double, 3> x = v.point(p);
          std::copy(x.begin(), x.end(), bg->mesh.points.begin() + 3 * p);
        }
        bg->mesh.tets.resize(static_cast<size_t>(4 * v.numberOfTets()));
        for (tetviz::Id t = 0; t < v.numberOfTets(); ++t)
          std::copy(v.tets[t], v.tets[t] + 4, bg->mesh.tets.begin() + 4 * t);
        I.start(bg);
        I.JustStarted = true;
        I.Message = "lifting in the background; MPVO until it is certified";
        needMPVO = true;
      }
      else
      {
        tetviz::LiftingOptions o;
        o.nonConvex = this->NonConvex;
        o.timeLimit = this->TimeLimit;
        tvSort::gridOrigin(grid, o.grid); // split from a structured grid: smooth-basis start
        const tetviz::LiftingResult L = tetviz::computeLifting(bridge.view, o, monitor);
        I.Projectivity = tvSort::code(L.projectivity);
        I.Global = tvSort::code(L.global);
        I.Certified = L.certified;
        I.Delaunay = L.delaunay;
        I.Message = L.message;
        I.LiftingSeconds = L.stats.secondsTotal;
        if (L.projectivity == tetviz::Projectivity::Projective || this->Method == POWER)
          I.Spheres = L.spheres;
        if (I.Spheres.empty() && this->Method == POWER)
        {
          // No lifting: the circumspheres (the paraboloid), best effort.
          I.Spheres = tetviz::powerSpheres(bridge.view,
            std::vector<double>(static_cast<size_t>(bridge.view.numberOfPoints()), 0.0));
          I.Message += "; power sort with the circumspheres (no lifting)";
        }
      }
      if (!I.Spheres.empty())
      {
        I.Power.setSpheres(I.Spheres);
        I.HavePower = true;
      }
      if (this->Method == AUTO && (!I.HavePower || (!I.Stored && I.Projectivity != 1)))
        needMPVO = true;
    }
    if (needMPVO)
    {
      I.Mpvo.setMesh(bridge.view, nullptr, monitor);
      I.HaveMPVO = true;
      if (this->Method == AUTO)
        I.HavePower = false; // the lifting failed: MPVO is the safer order
    }
    I.Ok = true;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "preparing the visibility sort: " << e.what());
    I.Ok = false;
  }
  return I.Ok;
}

void tvPowerDiagramSort::InitTraversal()
{
  Internals& I = *this->Internal;
  I.Position = 0;
  I.Order.clear();
  I.OrderIds.clear();
  I.Cycles = 0;
  const vtkIdType n = this->Input ? this->Input->GetNumberOfCells() : 0;
  const bool prepared = this->Prepare();
  // The traversal that started a background lifting is MPVO's whatever the
  // thread's progress (deterministic first frame); later ones take it.
  if (prepared && !I.JustStarted)
    this->AdoptBackgroundLifting();
  I.JustStarted = false;
  if (!prepared || !this->Camera)
  {
    if (this->Input && !this->Camera)
    {
      vtkErrorMacro("no camera");
    }
    // Unsorted rather than nothing.
    I.OrderIds.resize(static_cast<size_t>(n));
    std::iota(I.OrderIds.begin(), I.OrderIds.end(), vtkIdType(0));
    return;
  }
  vtkNew<vtkTimerLog> timer;
  timer->StartTimer();
  // The view in the input's coordinates.
  tetviz::View view;
  if (this->Camera->GetParallelProjection())
  {
    double d[4] = { 0, 0, 0, 0 };
    this->Camera->GetDirectionOfProjection(d);
    d[3] = 0.0;
    if (this->InverseModelTransform)
      this->InverseModelTransform->MultiplyPoint(d, d);
    view = tetviz::View::orthographic({ d[0], d[1], d[2] });
  }
  else
  {
    double p[4] = { 0, 0, 0, 1 };
    this->Camera->GetPosition(p);
    p[3] = 1.0;
    if (this->InverseModelTransform)
      this->InverseModelTransform->MultiplyPoint(p, p);
    if (p[3] != 0.0 && p[3] != 1.0)
      for (int c = 0; c < 3; ++c)
        p[c] /= p[3];
    view = tetviz::View::perspective({ p[0], p[1], p[2] });
  }
  const tetviz::SortDirection dir = this->Direction == vtkVisibilitySort::FRONT_TO_BACK
    ? tetviz::SortDirection::FrontToBack
    : tetviz::SortDirection::BackToFront;
  if (I.HavePower)
  {
    I.Power.sort(view, dir, I.Order);
    I.LastMethod = POWER;
  }
  else
  {
    tetviz::MPVOSort::Stats st;
    I.Mpvo.sort(view, dir, I.Order, &st);
    I.Cycles = st.cyclesBroken;
    I.LastMethod = MPVO;
  }
  I.OrderIds.assign(I.Order.begin(), I.Order.end());
  timer->StopTimer();
  I.SortSeconds = timer->GetElapsedTime();
}

vtkIdTypeArray* tvPowerDiagramSort::GetNextCells()
{
  Internals& I = *this->Internal;
  const vtkIdType n = static_cast<vtkIdType>(I.OrderIds.size());
  if (I.Position >= n)
    return nullptr;
  const vtkIdType k = std::min<vtkIdType>(this->MaxCellsReturned, n - I.Position);
  I.Cells->SetNumberOfValues(k);
  std::memcpy(I.Cells->GetPointer(0), I.OrderIds.data() + I.Position, static_cast<size_t>(k) * sizeof(vtkIdType));
  I.Position += k;
  return I.Cells;
}

bool tvPowerDiagramSort::AdoptBackgroundLifting()
{
  Internals& I = *this->Internal;
  std::shared_ptr<LiftingJob> bg = I.Background;
  if (!bg)
    return false;
  tetviz::LiftingResult L;
  std::string error;
  std::vector<std::string> warnings;
  bool aborted = false;
  {
    std::lock_guard<std::mutex> lock(bg->mutex);
    if (!bg->done)
      return false;
    L = std::move(bg->result);
    error = bg->error;
    aborted = bg->aborted;
    warnings.swap(bg->warnings);
  }
  if (I.Thread.joinable())
    I.Thread.join(); // it has finished: returns at once
  I.Background = nullptr;
  for (const std::string& w : warnings)
  {
    vtkWarningMacro(<< w);
  }
  if (!error.empty())
  {
    vtkWarningMacro(<< "background lifting: " << error << "; MPVO is kept");
    I.Message = "background lifting failed (" + error + "); MPVO";
    return true;
  }
  if (aborted)
  {
    I.Message = "background lifting stopped; MPVO";
    return true;
  }
  I.Projectivity = tvSort::code(L.projectivity);
  I.Global = tvSort::code(L.global);
  I.Certified = L.certified;
  I.Delaunay = L.delaunay;
  I.LiftingSeconds = L.stats.secondsTotal;
  if (L.projectivity != tetviz::Projectivity::Projective || L.spheres.empty())
  {
    I.Message = L.message + "; MPVO is kept";
    return true;
  }
  I.Message = L.message + " (lifted in the background)";
  I.Spheres = L.spheres;
  I.SphereArray = nullptr;
  I.Power.setSpheres(I.Spheres);
  I.HavePower = true;
  // Keep the lifting for the next run: as the input's arrays (the cache
  // follows the modification).
  vtkUnstructuredGrid* grid = vtkUnstructuredGrid::SafeDownCast(this->Input);
  if (this->StoreLifting && grid && grid == I.Input && static_cast<size_t>(grid->GetNumberOfCells()) * 4 == L.spheres.size())
  {
    tvSort::storeLifting(grid, L);
    I.InputTime = grid->GetMTime();
  }
  return true;
}

bool tvPowerDiagramSort::GetLiftingPending()
{
  this->AdoptBackgroundLifting();
  return this->Internal->Background != nullptr;
}

bool tvPowerDiagramSort::WaitForLifting(double seconds)
{
  std::shared_ptr<LiftingJob> bg = this->Internal->Background;
  if (bg)
  {
    std::unique_lock<std::mutex> lock(bg->mutex);
    if (seconds < 0)
      bg->finished.wait(lock, [&bg]() { return bg->done; });
    else
      bg->finished.wait_for(lock, std::chrono::duration<double>(seconds), [&bg]() { return bg->done; });
  }
  return !this->GetLiftingPending();
}

int tvPowerDiagramSort::GetProjectivity() const { return this->Internal->Projectivity; }
int tvPowerDiagramSort::GetGlobalProjectivity() const { return this->Internal->Global; }
bool tvPowerDiagramSort::GetCertified() const { return this->Internal->Certified; }
bool tvPowerDiagramSort::GetDelaunay() const { return this->Internal->Delaunay; }
bool tvPowerDiagramSort::GetUsedStoredSpheres() const { return this->Internal->Stored; }
const char* tvPowerDiagramSort::GetLiftingMessage() const { return this->Internal->Message.c_str(); }
double tvPowerDiagramSort::GetLiftingSeconds() const { return this->Internal->LiftingSeconds; }
int tvPowerDiagramSort::GetLastMethod() const { return this->Internal->LastMethod; }
bool tvPowerDiagramSort::GetLastOrderIsExact() const
{
  const Internals& I = *this->Internal;
  return I.Ok && I.HavePower && I.LastMethod == POWER && I.Certified && I.Projectivity == 1 && I.Global == 1;
}
vtkIdType tvPowerDiagramSort::GetCyclesBroken() const { return this->Internal->Cycles; }
double tvPowerDiagramSort::GetLastSortSeconds() const { return this->Internal->SortSeconds; }
const vtkIdType* tvPowerDiagramSort::GetOrder() const { return this->Internal->OrderIds.data(); }
vtkIdType tvPowerDiagramSort::GetOrderSize() const { return static_cast<vtkIdType>(this->Internal->OrderIds.size()); }

vtkDoubleArray* tvPowerDiagramSort::GetSphereArray()
{
  Internals& I = *this->Internal;
  if (I.Spheres.empty())
    return nullptr;
  if (!I.SphereArray)
    I.SphereArray = tvSort::sphereArray(I.Spheres, this->SphereArrayName ? this->SphereArrayName : tvSort::kSphereArray);
  return I.SphereArray;
}

void tvPowerDiagramSort::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Method: " << (this->Method == AUTO ? "AUTO" : this->Method == POWER ? "POWER" : "MPVO") << "\n";
  os << indent << "SphereArrayName: " << (this->SphereArrayName ? this->SphereArrayName : "(none)") << "\n";
  os << indent << "NonConvex: " << this->NonConvex << "\n";
  os << indent << "TimeLimit: " << this->TimeLimit << "\n";
  os << indent << "BackgroundLifting: " << this->BackgroundLifting << " (pending "
     << (this->Internal->Background != nullptr) << ")\n";
  os << indent << "StoreLifting: " << this->StoreLifting << "\n";
  os << indent << "Projectivity: " << this->Internal->Projectivity << " (global " << this->Internal->Global
     << ", certified " << this->Internal->Certified << ")\n";
  os << indent << "LiftingMessage: " << this->Internal->Message << "\n";
}
