#pragma once
// Releasing the GIL while the library works, safely at the interpreter's
// shutdown. A daemon thread may be inside a call (rendering, loading) when
// the main thread finalizes the interpreter. Taking the GIL back then would
// end the thread from inside a destructor (CPython exits a thread that asks
// for the GIL during finalization: std::terminate through a noexcept frame),
// and the process's exit would destroy the library's state (the shared
// renderer, the GL driver) under the running call. So: an atexit hook,
// registered at import, waits for the calls in flight; in another thread
// than the finalizing one, a call that ends after shutdown began, or one
// that starts then, parks its thread for good instead of touching Python
// again (the process is ending).

#include <pybind11/pybind11.h>

namespace pbpr::python {

/// The GIL released for the scope (held on entry, taken back at exit), as
/// above: in another thread than the finalizing one once shutdown began,
/// the constructor or the destructor does not return.
class GilRelease {
 public:
  GilRelease();
  ~GilRelease();
  GilRelease(const GilRelease&) = delete;
  GilRelease& operator=(const GilRelease&) = delete;

  /// Whether a GilRelease may be made now on this thread (false in another
  /// thread than the finalizing one once shutdown began). Needs the GIL.
  static bool available();

 private:
  PyThreadState* state_ = nullptr;
};

/// Registers the atexit hook that waits for the calls in flight, and a
/// fresh count of them in a forked child.
void registerShutdownWait();

}  // namespace pbpr::python
