// Child processes without a shell: the arguments reach the program as they are, so nothing in a
// path or a name is ever interpreted (no quoting, no injection).
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace manta {

struct ProcessOptions {
  std::filesystem::path workingDirectory;          ///< empty: the caller's
  std::filesystem::path output;                    ///< stdout and stderr to this file (truncated); empty: inherited
  std::map<std::string, std::string> environment;  ///< set in the child (on top of the caller's environment)
};

/// Runs argv[0] (searched on PATH) with the arguments and waits. Returns its exit status,
/// 128 + the signal number if a signal ended it, or -1 if it could not be started.
int runProcess(const std::vector<std::string>& argv, const ProcessOptions& options = {});

/// Whether a program is on PATH (an executable file there; no shell involved).
bool onPath(const std::string& program);

}  // namespace manta
