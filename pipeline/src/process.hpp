// Child processes without a shell: the arguments go to the program as they are (no quoting, no
// injection through paths or names).
#pragma once

#include <string>
#include <vector>

namespace manta::pipeline {

/// Runs argv[0] (searched on PATH) with the arguments and waits; returns its exit status, or
/// -1 if it could not be started or did not exit normally.
int runProcess(const std::vector<std::string>& argv);

}  // namespace manta::pipeline
