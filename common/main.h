#pragma once
// A program's main, as the three programs run it: the exit codes (0 ok,
// 1 runtime or input error, 2 usage error), --version, and the mapping of
// exceptions to exit codes with one "PROGRAM: message" line on stderr.

#include <CLI/CLI.hpp>
#include <functional>

namespace pbpr::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitRuntime = 1;
inline constexpr int kExitUsage = 2;

/// The --help footer lines of the exit codes and of PBPR_BACKEND.
inline constexpr const char* kExitCodesFooter =
    "Exit codes: 0 success, 1 runtime or input-data error, 2 usage error.";
inline constexpr const char* kBackendFooter =
    "Environment: PBPR_BACKEND=auto|egl|osmesa picks the GL context when --backend is not given.";

/// --version: "PROGRAM VERSION (libpbpr RUNTIME-VERSION)", PROGRAM being
/// the app's name.
void addVersionFlag(CLI::App& app);

/// Parses the command line into `app`, then runs `body` and returns its exit
/// code. --help and --version exit 0; a parse error exits 2 with
/// "PROGRAM: what (run 'PROGRAM --help' for usage)". From `body`,
/// pbpr::UsageError exits 2 and any other std::exception 1, each with
/// "PROGRAM: what". PROGRAM is the app's name. Nothing goes to stdout.
int runMain(CLI::App& app, int argc, char** argv, const std::function<int()>& body);

}  // namespace pbpr::app
