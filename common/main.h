#pragma once
// A program's main, as the three programs run it: the exit codes (0 ok,
// 1 runtime or input error, 2 usage error), --version, and the mapping of
// exceptions to exit codes with one "PROGRAM: message" line on stderr.

#include <CLI/CLI.hpp>
#include <functional>
#include <utility>

#include "common/help_export.h"

namespace pbpr::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitRuntime = 1;
inline constexpr int kExitUsage = 2;

/// The --help footer lines of the exit codes and of PBPR_BACKEND.
inline constexpr const char* kExitCodesFooter =
    "Exit codes: 0 success, 1 runtime or input-data error, 2 usage error.";
inline constexpr const char* kBackendFooter =
    "Environment: PBPR_BACKEND=auto|egl|osmesa picks the GL context when --backend is not given.";

/// The ENVIRONMENT entries of the man pages: PBPR_BACKEND (the programs
/// that take --backend) and PBPR_GL_CHECKS (all).
inline constexpr std::pair<const char*, const char*> kBackendVariable = {
    "PBPR_BACKEND",
    "auto, egl or osmesa: the GL context, when --backend is not given (default: auto, EGL then "
    "OSMesa)."};
inline constexpr std::pair<const char*, const char*> kGlChecksVariable = {
    "PBPR_GL_CHECKS",
    "Set to anything but 0: check for GL errors after each GL step and fail at the first, naming "
    "the step and its source line (slower)."};

/// --version: "PROGRAM VERSION (libpbpr RUNTIME-VERSION)", PROGRAM being
/// the app's name.
void addVersionFlag(CLI::App& app);

/// Parses the command line into `app`, then runs `body` and returns its exit
/// code. First, `PROGRAM --help-man` and `PROGRAM --help-completion bash`
/// print the man page (with `manual`) and the bash completion (help_export.h). --help and --version
/// exit 0; a parse error exits 2 with "PROGRAM: what (run 'PROGRAM --help' for usage)". From
/// `body`, pbpr::UsageError exits 2 and any other std::exception 1, each with "PROGRAM: what".
/// PROGRAM is the app's name. Nothing goes to stdout.
int runMain(CLI::App& app, int argc, char** argv, const std::function<int()>& body,
            const Manual& manual = {});

}  // namespace pbpr::app
