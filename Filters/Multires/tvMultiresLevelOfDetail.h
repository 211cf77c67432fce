/**
 * @class   tvMultiresLevelOfDetail
 * @brief   Picks the level of detail of a multiresolution model that fits a frame-time budget.
 *
 * Interactive rendering with levels of detail (thesis 6.1/6.2): while the
 * camera moves, render the finest level whose rendering fits FrameBudget
 * seconds; when it stops, the full resolution (the level at StillError,
 * default 0: the finest of the model). The cost is calibrated from the frames
 * rendered so far (tetviz::FrameBudget over the last CalibrationFrames
 * frames: seconds per tet, or with the frames' pixel fragments a cost of a
 * tet term and a fragment term, times a safety factor from its prediction
 * errors), so the caller reports the seconds each frame took (and, from a
 * mapper that counts them, its fragments:
 * tvProjectedTetrahedraMapper::GetLastNumberOfFragments) with RecordFrame;
 * nothing here reads a clock (a test may report the seconds of a cost model
 * instead).
 *
 *   vtkNew<tvMultiresExtract> ex;   ex->SetInputData(model);
 *   vtkNew<tvMultiresLevelOfDetail> lod;
 *   lod->SetExtract(ex);  lod->SetFrameBudget(0.05);
 *   while (moving) {
 *     mapper->SetInputData(lod->SelectLevel(true));
 *     ... render, time it ...
 *     lod->RecordFrame(seconds, mapper->GetLastNumberOfFragments());
 *   }
 *   mapper->SetInputData(lod->SelectLevel(false));   // the still frame
 *
 * The next frame's view (SetCamera, SetViewSize; optional, as the mapper
 * will see it, the model in world coordinates) makes the choice follow the
 * view: a turntable changes the fragments of one level by 2.6x on Blunt Fin.
 * With a camera, SelectLevel estimates the fragments of the candidate level
 * in that view from its geometry (tetviz::estimateFragments: the projected
 * area of every tet), asks the calibration again with that estimate, and
 * extracts again when another count fits (at most 3 tries, and a fourth
 * extraction to go back to the largest count that fitted: the one
 * returned predicted within the budget when any was); the estimate is
 * recorded with the frame, so the calibration learns the ratio of measured to
 * estimated fragments (GetLastEstimatedFragments, GetLastNumberOfExtractions).
 *
 * A moving level is the extractor's tet-budget level (SetMaximumNumberOfTets:
 * the finest uniform level within the count, or with the extractor's focus
 * sphere on, the finest selective refinement within it; never fewer than the
 * model's coarsest level, which is used when no finer one fits), so it is
 * conforming and within its reported accuracy (GetLastError). The levels are
 * the extractor's output, kept between calls: a level asked for again costs
 * nothing, a new one the query and the copy.
 */
#ifndef tvMultiresLevelOfDetail_h
#define tvMultiresLevelOfDetail_h

#include "tvFiltersMultiresModule.h"
#include <vtkObject.h>
#include <vtkSmartPointer.h>

#include <memory>

class tvMultiresExtract;
class vtkCamera;
class vtkUnstructuredGrid;

class TVFILTERSMULTIRES_EXPORT tvMultiresLevelOfDetail : public vtkObject
{
public:
  static tvMultiresLevelOfDetail* New();
  vtkTypeMacro(tvMultiresLevelOfDetail, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The extractor (its input: the model). Its Error and
  /// MaximumNumberOfTets are set by SelectLevel; its focus settings are kept.
  void SetExtract(tvMultiresExtract* extract);
  tvMultiresExtract* GetExtract();

  ///@{
  /// The view of the next frame (optional; not copied: set it up before each
  /// SelectLevel) and its image size in pixels (both needed for the estimate;
  /// default 0 0: no estimate).
  void SetCamera(vtkCamera* camera);
  vtkCamera* GetCamera();
  vtkSetVector2Macro(ViewSize, int);
  vtkGetVector2Macro(ViewSize, int);
  ///@}

  ///@{
  /// Seconds allowed to a frame while the camera moves (> 0). Default 0.1.
  vtkSetMacro(FrameBudget, double);
  vtkGetMacro(FrameBudget, double);
  ///@}

  ///@{
  /// Accuracy of the still frame, percent (default 0: the full resolution);
  /// a moving level is never finer.
  vtkSetMacro(StillError, double);
  vtkGetMacro(StillError, double);
  ///@}

  ///@{
  /// Tets of the first moving frame, before anything is calibrated (default
  /// 20000); frames of the calibration (default 4); the share of the budget
  /// aimed at (default 0.9: a little room for the frame's variance).
  vtkSetMacro(InitialNumberOfTets, vtkIdType);
  vtkGetMacro(InitialNumberOfTets, vtkIdType);
  vtkSetMacro(CalibrationFrames, int);
  vtkGetMacro(CalibrationFrames, int);
  vtkSetMacro(BudgetMargin, double);
  vtkGetMacro(BudgetMargin, double);
  ///@}

  /// The level to render next: moving, the finest within the calibrated tet
  /// count; still, the level at StillError. Runs the extraction (nothing when
  /// the level is the last one); null on an error (reported by the extractor
  /// or as this object's error: a bad budget, no extractor).
  vtkUnstructuredGrid* SelectLevel(bool moving);

  /// The seconds the last selected level took to render (moving or still:
  /// both calibrate) and, when the mapper counts them, its pixel fragments
  /// (< 0: not counted). The fragment term is used while every frame of the
  /// calibration window reported fragments.
  void RecordFrame(double seconds);
  void RecordFrame(double seconds, double fragments);

  /// Forget the calibration (the image size, the transfer function or the
  /// renderer changed). Also done when FrameBudget changes.
  void ResetCalibration();

  ///@{
  /// Of the last SelectLevel: moving or still, the tet count asked for (0:
  /// none, the still frame), the level's tets and accuracy (percent); the
  /// calibrated seconds per tet (0 before any frame) and the frames recorded.
  bool GetLastMoving() const { return this->LastMoving; }
  vtkIdType GetLastMaximumNumberOfTets() const { return this->LastMaximumNumberOfTets; }
  vtkIdType GetLastNumberOfTets() const { return this->LastNumberOfTets; }
  double GetLastError() const { return this->LastError; }
  double GetSecondsPerTet() const;
  int GetNumberOfRecordedFrames() const;
  /// The calibrated cost of a frame of n tets (seconds, safety factor
  /// included; 0 before any frame) and the safety factor (1 before any frame).
  double GetPredictedSeconds(vtkIdType n) const;
  double GetSafetyFactor() const;
  /// Of the last SelectLevel with a camera: the estimated fragments of the
  /// level in the camera's view (-1: no camera), the prediction from it
  /// (seconds, safety included; 0 before the calibration uses estimates), and
  /// the extractions it ran (1 to 4).
  double GetLastEstimatedFragments() const { return this->LastEstimatedFragments; }
  double GetLastPredictedSeconds() const { return this->LastPredictedSeconds; }
  int GetLastNumberOfExtractions() const { return this->LastNumberOfExtractions; }
  /// Measured per estimated fragment, as calibrated (1 before any).
  double GetFragmentRatio() const;
  ///@}

protected:
  tvMultiresLevelOfDetail();
  ~tvMultiresLevelOfDetail() override;

  double FrameBudget = 0.1;
  double StillError = 0.0;
  vtkIdType InitialNumberOfTets = 20000;
  int CalibrationFrames = 4;
  double BudgetMargin = 0.9;
  bool LastMoving = false;
  vtkIdType LastMaximumNumberOfTets = 0;
  vtkIdType LastNumberOfTets = 0;
  double LastError = 0.0;
  int ViewSize[2] = { 0, 0 };
  double LastEstimatedFragments = -1.0;
  double LastPredictedSeconds = 0.0;
  int LastNumberOfExtractions = 0;

private:
  tvMultiresLevelOfDetail(const tvMultiresLevelOfDetail&) = delete;
  void operator=(const tvMultiresLevelOfDetail&) = delete;
  struct Internal;
  std::unique_ptr<Internal> State;
};

#endif
