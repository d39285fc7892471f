// The programs' main: parsing, exit codes, exceptions to messages (main.h).

#include "common/main.h"

#include <pbpr/error.h>
#include <pbpr/version.h>

#include <iostream>
#include <string>

namespace pbpr::app {

void addVersionFlag(CLI::App& app) {
  app.set_version_flag(
      "--version", app.get_name() + " " + kVersionString + " (libpbpr " + runtimeVersion() + ")");
}

int runMain(CLI::App& app, int argc, char** argv, const std::function<int()>& body,
            const Manual& manual) {
  const std::string& program = app.get_name();
  if (const int exported = answerHelpExport(app, argc, argv, manual); exported >= 0)
    return exported;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << program << ": " << e.what() << " (run '" << program << " --help' for usage)\n";
    return kExitUsage;
  }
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

}  // namespace pbpr::app
