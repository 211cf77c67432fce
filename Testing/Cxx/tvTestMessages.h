// Shared test harness: collects the ErrorEvent / WarningEvent messages of
// the algorithms it observes (and of their executives, which report
// "returned failure"), so tests assert on clear errors instead of console text.
#pragma once

#include <vtkAlgorithm.h>
#include <vtkCommand.h>
#include <vtkExecutive.h>

#include <string>
#include <vector>

namespace tvtest
{
class Messages : public vtkCommand
{
public:
  static Messages* New() { return new Messages; }
  void Execute(vtkObject*, unsigned long event, void* callData) override
  {
    const std::string text = callData ? static_cast<const char*>(callData) : "";
    (event == vtkCommand::ErrorEvent ? this->Errors : this->Warnings).push_back(text);
  }
  void observe(vtkAlgorithm* alg)
  {
    alg->AddObserver(vtkCommand::ErrorEvent, this);
    alg->AddObserver(vtkCommand::WarningEvent, this);
    alg->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, this);
  }
  bool errorContains(const std::string& what) const
  {
    for (const auto& e : this->Errors)
      if (e.find(what) != std::string::npos)
        return true;
    return false;
  }
  bool hasError(const std::string& what) const { return this->errorContains(what); }
  std::string all() const
  {
    std::string s;
    for (const auto& e : this->Errors)
      s += "[E] " + e + "\n";
    for (const auto& w : this->Warnings)
      s += "[W] " + w + "\n";
    return s;
  }
  std::vector<std::string> Errors, Warnings;
};
} // namespace tvtest
