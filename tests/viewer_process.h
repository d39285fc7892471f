#pragma once
// How the viewer's test files run pbpr-viewer (PBPR_VIEWER_EXE): directly,
// on the test binary's own Xvfb (display_test_main.cpp), so the exit code
// and the output are the viewer's own.

#include <string>
#include <vector>

#include "run_process.h"

namespace pbpr::test {

/// pbpr-viewer with `args`, stopped after 300 s.
inline ProcessResult runViewer(std::vector<std::string> args) {
  args.insert(args.begin(), PBPR_VIEWER_EXE);
  return runProcess(args, {}, 300.0);
}

}  // namespace pbpr::test
