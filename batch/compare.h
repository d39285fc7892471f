#pragma once
// pbpr-batch compare A.png B.png [--diff FILE.png] [--json] [--max-diff N] [--min-ssim S]

#include <CLI/CLI.hpp>
#include <string>

namespace pbpr::cli {

struct CompareArgs {
  std::string a;
  std::string b;
  std::string diff;
  bool json = false;
  double maxDiff = -1.0;  ///< < 0: no threshold
  double minSsim = -1.0;  ///< < 0: no threshold
};

/// Adds the `compare` subcommand's options to `cmd`.
void addCompareOptions(CLI::App& cmd, CompareArgs& args);

/// Runs it; returns the exit code (0 ran, 1 a threshold missed or a file
/// unreadable; usage errors throw pbpr::UsageError).
int runCompare(const CompareArgs& args);

}  // namespace pbpr::cli
