// The viewer's window on the test binary's own Xvfb (ctest viewer_window):
// it opens, draws two frames and exits 0. The display itself
// (VirtualDisplay, support/display.h): a second server takes another
// display and is reaped when stopped; a program that is not there, one that
// exits at once and one that never names its display are errors saying
// what failed, the last two stopped and reaped.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "display.h"
#include "image_compare.h"
#include "run_process.h"

namespace fs = std::filesystem;
using pbpr::test::ProcessResult;
using pbpr::test::runProcess;
using pbpr::test::VirtualDisplay;

namespace {

// A stand-in for Xvfb: a shell script of `body` under the scratch folder.
std::string fakeXvfb(const std::string& name, const std::string& body) {
  const fs::path path = fs::path(pbpr::test::scratchDir("virtual_display")) / name;
  std::ofstream(path) << "#!/bin/sh\n" << body << "\n";
  fs::permissions(path, fs::perms::owner_all, fs::perm_options::replace);
  return path.string();
}

// The message VirtualDisplay(program, timeout) throws ("" when it starts).
std::string startError(const std::string& program, double timeoutSeconds) {
  try {
    VirtualDisplay display(program, timeoutSeconds);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ViewerWindow, OpensAndDrawsFrames) {
  const ProcessResult r =
      runProcess({PBPR_VIEWER_EXE, "builtin:sphere", "--frames", "2"}, {}, 100.0);
  EXPECT_FALSE(r.timedOut);
  EXPECT_EQ(r.exitCode, 0) << r.err;
}

TEST(VirtualDisplay, ASecondServerTakesAnotherDisplayAndIsReapedWhenStopped) {
  const char* ours = std::getenv("DISPLAY");
  ASSERT_NE(ours, nullptr) << "the test environment sets DISPLAY";
  VirtualDisplay second(PBPR_XVFB);
  EXPECT_NE(second.name(), ours);
  EXPECT_EQ(second.name(), ":" + std::to_string(second.number()));
  EXPECT_TRUE(fs::exists("/tmp/.X11-unix/X" + std::to_string(second.number())));
  const pid_t pid = second.pid();
  second.stop();
  errno = 0;
  EXPECT_EQ(::waitpid(pid, nullptr, WNOHANG), -1) << "the server is not reaped";
  EXPECT_EQ(errno, ECHILD);
  second.stop();  // a second stop does nothing
}

TEST(VirtualDisplay, AProgramThatIsNotThereIsAnErrorNamingIt) {
  const std::string e = startError("/no/such/Xvfb", 5.0);
  EXPECT_NE(e.find("Xvfb (/no/such/Xvfb) could not be started: No such file"), std::string::npos)
      << e;
}

TEST(VirtualDisplay, AServerThatExitsAtOnceIsAnErrorWithItsLog) {
  const std::string e =
      startError(fakeXvfb("exits.sh", "echo 'no screen for you' >&2\nexit 3"), 20.0);
  EXPECT_NE(e.find("closed -displayfd without naming a display"), std::string::npos) << e;
  EXPECT_NE(e.find("stopped: it exited with status 3"), std::string::npos) << e;
  EXPECT_NE(e.find("no screen for you"), std::string::npos) << e;
}

TEST(VirtualDisplay, AServerThatNamesNoDisplayTimesOutAndIsReaped) {
  // The script becomes sleep, which SIGTERM ends: "ended by signal 15" is
  // the status waitpid gave back.
  const std::string e = startError(fakeXvfb("hangs.sh", "exec sleep 60"), 0.5);
  EXPECT_NE(e.find("wrote no display number on -displayfd within 0.5 s"), std::string::npos) << e;
  EXPECT_NE(e.find("stopped: it ended by signal 15"), std::string::npos) << e;
}
