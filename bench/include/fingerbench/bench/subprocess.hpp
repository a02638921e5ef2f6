#pragma once
// Running a helper program (the Python plot scripts) without a shell.
#include <string>
#include <vector>

namespace fingerbench::bench {

// Runs args[0] (a path) with args, waits; returns its exit status, or -1 when it could not be
// started or did not exit normally.
int run_program(const std::vector<std::string>& args);

}  // namespace fingerbench::bench
