// The shared command-line options (options.h).

#include "common/options.h"

#include <pbpr/builtin.h>
#include <pbpr/renderer.h>

#include <cmath>
#include <cstdlib>
#include <optional>

namespace pbpr::app {

CLI::Option* addBackendOption(CLI::App& cmd, std::string& backend) {
  return cmd
      .add_option(
          "--backend", backend,
          "GL context: auto (EGL, then OSMesa), egl or osmesa; default: $PBPR_BACKEND, else auto")
      ->check(CLI::IsMember({"auto", "egl", "osmesa"}, CLI::ignore_case));
}

Backend chosenBackend(const std::string& flag) {
  return resolveBackend(flag.empty() ? std::nullopt : std::optional<Backend>(parseBackend(flag)));
}

CLI::Validator finiteNumber() {
  return CLI::Validator(
      [](std::string& text) {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || !std::isfinite(v))
          return "must be a finite number, not '" + text + "'";
        return std::string();
      },
      "");
}

void addImageSizeOptions(CLI::App& cmd, int& width, int& height) {
  addOption(cmd, "--width", width, "Image width in pixels")->check(CLI::Range(1, kMaxImageSize));
  addOption(cmd, "--height", height, "Image height in pixels")->check(CLI::Range(1, kMaxImageSize));
}

std::vector<std::string> builtinInputs() {
  std::vector<std::string> inputs;
  for (std::string name : builtinNames()) {
    if (name.size() > 2 && name.compare(name.size() - 2, 2, ":N") == 0) name.pop_back();
    inputs.push_back("builtin:" + name);
  }
  return inputs;
}

}  // namespace pbpr::app
