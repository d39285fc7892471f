#include "display.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "image_compare.h"

extern char** environ;

namespace pbpr::test {
namespace {

using Clock = std::chrono::steady_clock;

// Milliseconds to the deadline for poll(), at least 0.
int msLeft(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
  return left.count() > 0 ? static_cast<int>(left.count()) : 0;
}

// The last `limit` bytes of a file ("" when it cannot be read).
std::string fileTail(const std::string& path, std::size_t limit = 2000) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  const std::string text = s.str();
  return text.size() > limit ? "..." + text.substr(text.size() - limit) : text;
}

std::string describeStatus(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    return "ended by signal " + std::to_string(sig) + " (" + ::strsignal(sig) + ")";
  }
  return "ended (wait status " + std::to_string(status) + ")";
}

// Waits until `fd` is readable or the deadline passes; false on the deadline.
bool waitReadable(int fd, Clock::time_point deadline) {
  for (;;) {
    pollfd p{fd, POLLIN, 0};
    const int n = ::poll(&p, 1, msLeft(deadline));
    if (n > 0) return true;
    if (n == 0) return false;
    if (errno != EINTR) throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
  }
}

// Whether the child has exited, leaving it to be reaped (WNOWAIT).
bool hasExited(pid_t pid) {
  siginfo_t info{};
  return ::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
         info.si_pid == pid;
}

// A file descriptor closed when it goes out of scope.
struct OwnedFd {
  int fd = -1;
  ~OwnedFd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

VirtualDisplay::VirtualDisplay(const std::string& xvfb, double timeoutSeconds) : program_(xvfb) {
  const Clock::time_point deadline =
      Clock::now() +
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeoutSeconds));
  std::ostringstream timeout;
  timeout << timeoutSeconds << " s";
  timeoutText_ = timeout.str();
  static int counter = 0;
  logPath_ = outputDir() + "/xvfb-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) +
             ".log";
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    throw std::runtime_error("a pipe for Xvfb's -displayfd: " + std::string(std::strerror(errno)));
  OwnedFd readEnd{fds[0]}, writeEnd{fds[1]};
  spawn(writeEnd.fd);
  // The server holds its own copy of the write end: once it exits, the
  // read end sees the end of the file instead of waiting for the deadline.
  ::close(writeEnd.fd);
  writeEnd.fd = -1;
  number_ = readDisplayNumber(readEnd.fd, deadline);
  name_ = ":" + std::to_string(number_);
  connect(deadline);
}

VirtualDisplay::~VirtualDisplay() {
  stop();
}

void VirtualDisplay::spawn(int displayFd) {
  // The pipe is close-on-exec, so that no other program this process
  // starts inherits it; the server's copy of the write end is dup2'd onto
  // another number, which clears the flag there alone.
  const int serverFd = displayFd == 3 ? 4 : 3;
  const std::string serverFdText = std::to_string(serverFd);
  // -terminate: the server exits once its last client (the connection this
  // object holds) is gone, so a test binary killed before its teardown
  // leaves no server behind.
  std::vector<std::string> args = {program_,       "-displayfd", serverFdText, "-screen",   "0",
                                   "1280x1024x24", "-nolisten",  "tcp",        "-terminate"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, logPath_.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  posix_spawn_file_actions_adddup2(&actions, displayFd, serverFd);
  // Default signal handling and no blocked signals in the server, whatever
  // the test binary set up: SIGTERM must stop it.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, all;
  sigemptyset(&none);
  sigfillset(&all);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &all);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  const int rc = ::posix_spawn(&pid_, program_.c_str(), &actions, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    throw std::runtime_error("Xvfb (" + program_ + ") could not be started: " + std::strerror(rc));
  }
  running_ = true;
}

int VirtualDisplay::readDisplayNumber(int readFd, Clock::time_point deadline) {
  std::string text;
  for (;;) {
    if (!waitReadable(readFd, deadline))
      fail("wrote no display number on -displayfd within " + timeoutText_);
    char buffer[64];
    const ssize_t n = ::read(readFd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail("reading its display number: " + std::string(std::strerror(errno)));
    if (n == 0) fail("closed -displayfd without naming a display");
    text.append(buffer, static_cast<std::size_t>(n));
    const std::size_t end = text.find('\n');
    if (end == std::string::npos) continue;
    try {
      std::size_t used = 0;
      const int number = std::stoi(text.substr(0, end), &used);
      if (used == end && number >= 0) return number;
    } catch (const std::exception&) {
    }
    fail("wrote '" + text.substr(0, end) + "' on -displayfd, not a display number");
  }
}

// Connects to the display's socket and sends the X11 connection setup
// (byte order, protocol 11.0, no authorization); the server answers once it
// serves clients. The connection stays open while the server runs.
void VirtualDisplay::connect(Clock::time_point deadline) {
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  const std::string socketPath = "/tmp/.X11-unix/X" + std::to_string(number_);
  std::snprintf(address.sun_path, sizeof address.sun_path, "%s", socketPath.c_str());
  for (;;) {
    connection_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (connection_ < 0) fail("a socket for " + socketPath + ": " + std::strerror(errno));
    if (::connect(connection_, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0)
      break;
    const int error = errno;
    ::close(connection_);
    connection_ = -1;
    if (hasExited(pid_)) fail("exited after naming display " + name_);
    if (msLeft(deadline) == 0)
      fail("accepted no connection on " + socketPath + " within " + timeoutText_ + ": " +
           std::strerror(error));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const unsigned char setup[12] = {'l', 0, 11, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  if (::send(connection_, setup, sizeof setup, MSG_NOSIGNAL) != static_cast<ssize_t>(sizeof setup))
    fail("the connection setup on " + socketPath + " failed: " + std::strerror(errno));
  unsigned char reply[8];
  std::size_t got = 0;
  while (got < sizeof reply) {
    if (!waitReadable(connection_, deadline))
      fail("did not answer the connection setup on " + socketPath + " within " + timeoutText_);
    const ssize_t n = ::recv(connection_, reply + got, sizeof reply - got, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("closed the connection on " + socketPath + " during its setup");
    got += static_cast<std::size_t>(n);
  }
  if (reply[0] == 0) fail("refused the connection on " + socketPath);
  if (reply[0] != 1) fail("asks for authentication on " + socketPath);
}

void VirtualDisplay::stop() {
  if (running_) {
    ::kill(pid_, SIGTERM);
    const Clock::time_point grace = Clock::now() + std::chrono::seconds(5);
    int status = 0;
    pid_t done = 0;
    while (done != pid_) {
      done = ::waitpid(pid_, &status, WNOHANG);
      if (done < 0 && errno != EINTR) break;
      if (done == 0 && Clock::now() > grace) {
        ::kill(pid_, SIGKILL);
        do {
          done = ::waitpid(pid_, &status, 0);
        } while (done < 0 && errno == EINTR);
        break;
      }
      if (done == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    status_ = done == pid_ ? describeStatus(status)
                           : "could not be waited for (" + std::string(std::strerror(errno)) + ")";
    running_ = false;
  }
  if (connection_ >= 0) {
    ::close(connection_);
    connection_ = -1;
  }
}

void VirtualDisplay::fail(const std::string& what) {
  // Stopped first: a server that hangs or dies is always reaped, and its
  // log is complete.
  const bool wasRunning = running_;
  stop();
  std::string message = "Xvfb (" + program_ + ") " + what;
  if (wasRunning) message += "; stopped: it " + status_;
  const std::string log = fileTail(logPath_);
  message += "; its log, " + logPath_ + (log.empty() ? ": empty" : ":\n" + log);
  throw std::runtime_error(message);
}

}  // namespace pbpr::test
