#pragma once
// Runs a program and captures its exit code, stdout and stderr (for the
// CLI tests). The child gets no standard input; a timeout kills it.

#include <map>
#include <string>
#include <vector>

namespace pbpr::test {

struct ProcessResult {
  int exitCode = -1;  ///< -1 when killed by a signal or the timeout
  int signal = 0;
  bool timedOut = false;
  std::string out;
  std::string err;
};

/// `runAsUid` >= 0 drops to that user (and group) in the child first: how a
/// test run as root sees an unreadable file. The child exits 126 when it
/// cannot switch.
/// `env` entries are set (value) or, with an empty value and unset=true
/// through a leading '-' in the key ("-DISPLAY"), removed.
ProcessResult runProcess(const std::vector<std::string>& argv,
                         const std::map<std::string, std::string>& env = {},
                         double timeoutSeconds = 120.0, int runAsUid = -1);

}  // namespace pbpr::test
