/**
 * @class   tvPVQuietExecutive
 * @brief   ParaView's executive without the second message of a failure
 *
 * When an algorithm's RequestData returns failure, VTK's executive prints
 * its own error ("Algorithm X returned failure for request: " and the whole
 * request, a dozen lines) after the algorithm's message. The TetViz classes
 * report every failure themselves, as one error message naming its cause
 * (a missing array, non-tetrahedral cells, a missing file), so the TetViz
 * proxies (executive="tvPVQuietExecutive" in the plugin's XML) run under this
 * vtkPVCompositeDataPipeline, which drops that second message and lets any
 * other error of the executive through: a bad input is one message in
 * ParaView's output.
 */
#ifndef tvPVQuietExecutive_h
#define tvPVQuietExecutive_h

#include "tvPVRepresentationModule.h" // For export macro
#include "vtkPVCompositeDataPipeline.h"

class TVPVREPRESENTATION_EXPORT tvPVQuietExecutive : public vtkPVCompositeDataPipeline
{
public:
  static tvPVQuietExecutive* New();
  vtkTypeMacro(tvPVQuietExecutive, vtkPVCompositeDataPipeline);

protected:
  tvPVQuietExecutive();
  ~tvPVQuietExecutive() override = default;

private:
  void OnError(vtkObject* caller, unsigned long event, void* message);

  tvPVQuietExecutive(const tvPVQuietExecutive&) = delete;
  void operator=(const tvPVQuietExecutive&) = delete;
};

#endif
