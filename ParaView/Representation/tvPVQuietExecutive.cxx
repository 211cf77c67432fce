#include "tvPVQuietExecutive.h"

#include "vtkCommand.h"
#include "vtkObjectFactory.h"
#include "vtkOutputWindow.h"

#include <cstring>

vtkStandardNewMacro(tvPVQuietExecutive);

tvPVQuietExecutive::tvPVQuietExecutive()
{
  // With an ErrorEvent observer, vtkErrorMacro passes the message here
  // instead of printing it.
  this->AddObserver(vtkCommand::ErrorEvent, this, &tvPVQuietExecutive::OnError);
}

void tvPVQuietExecutive::OnError(vtkObject*, unsigned long, void* message)
{
  const char* text = static_cast<const char*>(message);
  if (!text || std::strstr(text, "returned failure for request"))
  {
    return; // the algorithm has said why
  }
  vtkOutputWindowDisplayErrorText(text);
}
