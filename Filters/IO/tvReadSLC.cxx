// tvDatasetReader's SLC reader (vtkSLCReader).
#include "tvDatasetReaderInternal.h"

#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkSLCReader.h"
#include "vtkSmartPointer.h"

#include <string>

//------------------------------------------------------------------------------
vtkSmartPointer<vtkDataSet> tvDatasetReader::Internals::ReadSLC(tvDatasetReader* self)
{
  const std::string file = self->FileName;
  vtkNew<vtkSLCReader> reader;
  reader->SetFileName(file.c_str());
  vtkNew<MessageCatcher> catcher;
  catcher->Watch(reader);
  reader->Update();
  catcher->ThrowIfErrors("the SLC reader failed on " + file + ":");
  ForwardWarnings(self, *catcher);
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->ShallowCopy(reader->GetOutput());
  return out;
}
