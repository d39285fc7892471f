#pragma once
// An X server of a test binary's own: one Xvfb started with -displayfd (it
// picks a free display number and writes it on a pipe), waited for until it
// answers an X11 connection setup, and stopped with SIGTERM (SIGKILL after a
// grace period) and reaped when the object goes. The programs a test runs
// reach it through DISPLAY; nothing depends on xvfb-run or on another
// server of the machine.

#include <sys/types.h>

#include <chrono>
#include <string>

namespace pbpr::test {

class VirtualDisplay {
 public:
  /// Starts `xvfb` (the Xvfb program's path) and waits at most
  /// `timeoutSeconds` for it to name its display and answer on it. Throws
  /// std::runtime_error saying what failed (the program could not start,
  /// exited, named no display in time, refused the connection), with the
  /// tail of the server's log; the server is stopped and reaped first.
  explicit VirtualDisplay(const std::string& xvfb, double timeoutSeconds = 20.0);
  ~VirtualDisplay();
  VirtualDisplay(const VirtualDisplay&) = delete;
  VirtualDisplay& operator=(const VirtualDisplay&) = delete;

  /// The display's name for DISPLAY, ":N".
  const std::string& name() const { return name_; }
  int number() const { return number_; }
  /// The server's process id (reaped once stop() returns).
  pid_t pid() const { return pid_; }
  /// The server's stdout and stderr.
  const std::string& logPath() const { return logPath_; }

  /// SIGTERM, up to 5 s for it to exit, then SIGKILL; always reaps. Safe to
  /// call twice.
  void stop();

 private:
  std::string program_;
  std::string timeoutText_;  ///< "20 s", for the messages
  std::string logPath_;
  std::string name_;
  int number_ = -1;
  pid_t pid_ = -1;
  bool running_ = false;
  int connection_ = -1;  ///< the X11 connection held open while the server runs
  std::string status_;   ///< how the server ended, once reaped

  void spawn(int displayFd);
  int readDisplayNumber(int readFd, std::chrono::steady_clock::time_point deadline);
  void connect(std::chrono::steady_clock::time_point deadline);
  [[noreturn]] void fail(const std::string& what);
};

}  // namespace pbpr::test
