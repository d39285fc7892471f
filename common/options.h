#pragma once
// Command-line options the programs share (CLI11): --backend and the
// backend it picks, the image size, options whose --help shows the default.

#include <pbpr/context.h>

#include <CLI/CLI.hpp>
#include <string>
#include <type_traits>
#include <vector>

namespace pbpr::app {

/// Adds --backend auto|egl|osmesa to `cmd`, storing the name into `backend`
/// (empty when not given).
CLI::Option* addBackendOption(CLI::App& cmd, std::string& backend);

/// The backend to use: `flag` (a --backend value) when given, else
/// PBPR_BACKEND, else auto; throws UsageError for an unknown name.
Backend chosenBackend(const std::string& flag);

/// Refuses nan and inf: a range check lets nan through (every comparison
/// with it is false), and it would fail later, far from the flag.
CLI::Validator finiteNumber();

/// An option whose --help shows its default value; a floating-point one
/// takes finite numbers only.
template <typename T>
CLI::Option* addOption(CLI::App& cmd, const std::string& name, T& value, const std::string& help) {
  CLI::Option* option = cmd.add_option(name, value, help)->capture_default_str();
  if constexpr (std::is_floating_point_v<T>) option->check(finiteNumber());
  return option;
}

/// --width and --height of a rendered image, 1 to kMaxImageSize pixels.
void addImageSizeOptions(CLI::App& cmd, int& width, int& height);

/// builtin:scene, builtin:sphere, builtin:dense: (builtinNames(), as far as
/// what a name takes after it): the inputs an INPUT completes to.
std::vector<std::string> builtinInputs();

}  // namespace pbpr::app
