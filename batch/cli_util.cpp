#include "cli_util.h"

#include <pbpr/error.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>

namespace pbpr::cli {

glm::vec3 parseVec3(const std::string& text, const std::string& option) {
  glm::vec3 v(0.0f);
  std::size_t start = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t comma = text.find(',', start);
    const bool last = i == 2;
    if (last != (comma == std::string::npos)) {
      throw CLI::ValidationError(option, "expects three numbers x,y,z, got '" + text + "'");
    }
    const std::string part = text.substr(start, last ? std::string::npos : comma - start);
    char* end = nullptr;
    const float f = std::strtof(part.c_str(), &end);
    if (part.empty() || end != part.c_str() + part.size() || !std::isfinite(f)) {
      throw CLI::ValidationError(option, "'" + part + "' in '" + text + "' is not a finite number");
    }
    v[i] = f;
    start = comma + 1;
  }
  return v;
}

CLI::Validator vec3Validator() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        try {
          parseVec3(s, "");
        } catch (const CLI::ValidationError&) {
          return "expects three finite numbers x,y,z, got '" + s + "'";
        }
        return {};
      },
      "X,Y,Z");
}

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

int runGuarded(const char* program, const std::function<int()>& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return kExitRuntime;
  }
}

}  // namespace pbpr::cli
