#pragma once
// Helpers the pbpr-batch subcommands share: x,y,z values, the INPUT and
// denoising options and loading them, file extensions. What all three
// programs share (exit codes, --backend, timing) is in common/.

#include <CLI/CLI.hpp>
#include <functional>
#include <glm/glm.hpp>
#include <optional>
#include <string>

#include <pbpr/denoise.h>
#include <pbpr/io.h>
#include <vector>

namespace pbpr::cli {

/// Parses "x,y,z" (three finite numbers); throws CLI::ValidationError.
glm::dvec3 parseVec3(const std::string& text, const std::string& option);

/// CLI11 validator for "x,y,z" strings.
CLI::Validator vec3Validator();

/// The most frames per second --fps takes: beyond any player's rate.
inline constexpr double kMaxFps = 1000.0;

/// CLI11 validator for --fps: a number above 0 and at most kMaxFps, checked
/// with the flags (OpenCV's VideoWriter would refuse 0 only after every
/// frame was rendered).
CLI::Validator fpsValidator();

/// A path's extension in lower case, with its dot: ".png" for "A.PNG".
std::string lowerExtension(const std::string& path);

/// The inputs and denoising options shared by render, info and later
/// commands: INPUT... then --denoise and the step parameters.
struct InputArgs {
  std::vector<std::string> inputs;
  std::string denoise = "none";
  DenoiseOptions tuning;  ///< step parameters; which steps run comes from `denoise`
  /// Measure the sampling interval (a k-NN pass; denoising does it anyway).
  /// convert turns it off: a file does not store it.
  bool samplingInterval = true;
  bool strict = false;  ///< --strict: the load's warnings are errors (LoadOptions::strict)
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

/// The scale and offset of a single LAS or LAZ input (its metadata's
/// las.scale and las.offset); false when the load had several inputs or
/// other formats.
bool lasQuantizationOf(const LoadReport& report, glm::dvec3& scale, glm::dvec3& offset);

/// A LAS, LAZ or COPC writer's options keep the single LAS or LAZ input's
/// scale and offset, used when the cloud's positions hold them (its
/// records' integers come back unchanged).
template <class WriteOptions>
void keepLasQuantization(const LoadReport& report, WriteOptions& options) {
  glm::dvec3 scale(1.0), offset(0.0);
  if (!lasQuantizationOf(report, scale, offset)) return;
  options.keepQuantization = true;
  options.scale = scale;
  options.offset = offset;
}

}  // namespace pbpr::cli
