// The benches' way of measuring each renderer or method in a process of its
// own (a crash fails one row only; TBB and VTK start fresh; peak memory is
// the child's): runChild(f) forks, runs f in the child and waits.
#pragma once

#include <cstdio>
#include <cstring>
#include <exception>
#include <functional>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace tvbench
{
/// Empty when f returned 0, else why not ("crashed (Segmentation fault)",
/// "exit code 3", "fork failed").
inline std::string runChild(const std::function<int()>& f)
{
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid < 0)
    return "fork failed";
  if (pid == 0)
  {
    int rc = 1;
    try
    {
      rc = f();
    }
    catch (const std::exception& e)
    {
      std::fprintf(stderr, "%s\n", e.what());
    }
    std::fflush(stdout);
    _exit(rc);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFSIGNALED(status))
    return std::string("crashed (") + strsignal(WTERMSIG(status)) + ")";
  if (WIFEXITED(status) && WEXITSTATUS(status) != 0)
    return "exit code " + std::to_string(WEXITSTATUS(status));
  return {};
}
} // namespace tvbench
