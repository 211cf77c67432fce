// TetViz kernel: shared vocabulary of every algorithm (errors, progress, abort,
// logging, timing). Plain C++17, no VTK.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

namespace tetviz
{

using Id = std::int64_t;

/// Thrown by kernel algorithms on bad input. The VTK layer turns it into
/// vtkErrorMacro; the CLI into a one-line message and a non-zero exit code.
class Error : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// Thrown when the caller's abort callback answered true.
class Aborted : public Error
{
public:
  Aborted()
    : Error("aborted by the caller")
  {
  }
};

enum class LogLevel
{
  Debug = 0,
  Info = 1,
  Warning = 2,
  Error = 3
};

/// Progress, abort and logging hooks handed to every long-running algorithm.
/// All callbacks are optional. Algorithms call them from one thread only
/// (the calling thread), never from worker threads, at a bounded rate.
struct Monitor
{
  /// fraction in [0,1], and a short stage name ("adjacency", "interval tree", ...)
  std::function<void(double fraction, const char* stage)> progress;
  /// return true to stop the algorithm; it then throws tetviz::Aborted
  std::function<bool()> abort;
  /// messages: level, text
  std::function<void(LogLevel, const std::string&)> log;

  void report(double fraction, const char* stage) const
  {
    if (progress)
    {
      progress(fraction, stage);
    }
  }
  /// Throws Aborted when the caller asked to stop.
  void checkAbort() const
  {
    if (abort && abort())
    {
      throw Aborted();
    }
  }
  void message(LogLevel level, const std::string& text) const
  {
    if (log)
    {
      log(level, text);
    }
  }
  void info(const std::string& text) const { message(LogLevel::Info, text); }
  void warning(const std::string& text) const { message(LogLevel::Warning, text); }
};

/// A do-nothing monitor, for callers that need none.
inline const Monitor& silentMonitor()
{
  static const Monitor m;
  return m;
}

/// Wall-clock stopwatch (steady clock), in seconds.
class Timer
{
public:
  Timer()
    : Start(Clock::now())
  {
  }
  void reset() { this->Start = Clock::now(); }
  double seconds() const
  {
    return std::chrono::duration<double>(Clock::now() - this->Start).count();
  }
  double milliseconds() const { return 1e3 * this->seconds(); }

private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point Start;
};

/// Logs "stage: N ms" through the monitor when it goes out of scope.
class ScopedTimer
{
public:
  ScopedTimer(const Monitor& monitor, std::string stage)
    : M(monitor)
    , Stage(std::move(stage))
  {
  }
  ~ScopedTimer()
  {
    this->M.message(LogLevel::Debug, this->Stage + ": " + std::to_string(this->T.milliseconds()) + " ms");
  }
  double seconds() const { return this->T.seconds(); }

private:
  const Monitor& M;
  std::string Stage;
  Timer T;
};

/// Calls progress/abort at most every `stride` items, from the calling thread.
/// Progress goes from `from` to `to` (a stage that is part of a longer job).
class ProgressTicker
{
public:
  ProgressTicker(const Monitor& monitor, const char* stage, Id total, Id stride = 0, double from = 0.0,
    double to = 1.0)
    : M(monitor)
    , Stage(stage)
    , Total(total > 0 ? total : 1)
    , Stride(stride > 0 ? stride : (total / 100 > 1024 ? total / 100 : 1024))
    , From(from)
    , To(to)
  {
    this->M.report(this->From, this->Stage);
  }
  /// i = items done; cheap when not on a stride boundary.
  void tick(Id i)
  {
    if (i % this->Stride == 0)
    {
      this->M.checkAbort();
      this->M.report(
        this->From + (this->To - this->From) * static_cast<double>(i) / static_cast<double>(this->Total), this->Stage);
    }
  }
  void done() { this->M.report(this->To, this->Stage); }

private:
  const Monitor& M;
  const char* Stage;
  Id Total;
  Id Stride;
  double From;
  double To;
};

} // namespace tetviz
