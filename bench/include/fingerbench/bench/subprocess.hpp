#pragma once
// Running a helper program (the Python plot scripts, a child fingerbench) without a shell.
#include <filesystem>
#include <string>
#include <vector>

namespace fingerbench::bench {

// Runs args[0] (a path) with args, waits; returns its exit status, or -1 when it could not be
// started or did not exit normally.
int run_program(const std::vector<std::string>& args);

struct ProgramOptions {
  std::filesystem::path output;  // the child's stdout and stderr go here (truncated); empty: ours
  // "KEY=VALUE" entries set in the child's environment (replacing KEY's value), ours otherwise.
  std::vector<std::string> environment;
};

// As above, with the options. Throws std::runtime_error naming the program when it cannot be
// started; returns its exit status, or -1 when it did not exit normally.
int run_program(const std::vector<std::string>& args, const ProgramOptions& options);

// The last non-empty line of a text file ("" when it cannot be read): a child's error from its log.
std::string last_line(const std::filesystem::path& file);

}  // namespace fingerbench::bench
