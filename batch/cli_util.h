#pragma once
// Helpers the pbpr-batch subcommands share: option parsing that maps to the
// project's exit codes (0 ok, 1 runtime or input error, 2 usage error).

#include <CLI/CLI.hpp>
#include <functional>
#include <glm/glm.hpp>
#include <optional>
#include <string>

#include <pbpr/context.h>
#include <pbpr/denoise.h>
#include <pbpr/io.h>
#include <vector>

namespace pbpr::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitRuntime = 1;
inline constexpr int kExitUsage = 2;

/// Parses "x,y,z" (three finite numbers); throws CLI::ValidationError.
glm::vec3 parseVec3(const std::string& text, const std::string& option);

/// CLI11 validator for "x,y,z" strings.
CLI::Validator vec3Validator();

/// Adds --backend auto|egl|osmesa to `cmd`, storing into `backend`.
CLI::Option* addBackendOption(CLI::App& cmd, std::string& backend);

/// The backend to use: the flag when given, else PBPR_BACKEND, else auto.
Backend chosenBackend(const std::string& flag);

/// The inputs and denoising options shared by render, info and later
/// commands: INPUT... then --denoise and the step parameters.
struct InputArgs {
  std::vector<std::string> inputs;
  std::string denoise = "none";
  DenoiseOptions tuning;  ///< step parameters; which steps run comes from `denoise`
  /// Measure the sampling interval (a k-NN pass; denoising does it anyway).
  /// convert turns it off: a file does not store it.
  bool samplingInterval = true;
};
void addInputOptions(CLI::App& cmd, InputArgs& args);

/// Loads the inputs as asked, printing warnings and what denoising did on
/// stderr (unless quiet) and, with `progress`, the progress of loads that
/// take over 2 s (loadProgressPrinter). Nothing goes to stdout.
PointCloud loadFromArgs(const InputArgs& args, LoadReport* report = nullptr, bool quiet = false,
                        bool progress = true);

/// LoadOptions::progress for the command line: on stderr, silent for the
/// first 2 s of a file, then `loading FILE: 45% (110 of 240 MB, 2.1 s)` at
/// most every 2 s, and `loaded FILE: 240 MB in 3.1 s (77 MB/s)` at the end
/// of a load that took over 2 s.
std::function<void(const LoadProgress&)> loadProgressPrinter();

/// Runs `body`, mapping exceptions to exit codes and one "pbpr-batch: ..."
/// line on stderr.
int runGuarded(const char* program, const std::function<int()>& body);

}  // namespace pbpr::cli
