// GilRelease and the shutdown wait (gil.h).

#include "gil.h"

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace pbpr::python {

namespace py = pybind11;
namespace {

// The calls in flight and whether shutdown began. Never destroyed: parked
// threads and the process's exit must not see it go. A forked child starts
// a fresh one: the parent's other threads, and their calls, are not in it
// (and one of them may have held the mutex).
struct Gate {
  std::mutex mutex;
  std::condition_variable idle;
  int inFlight = 0;
  bool shuttingDown = false;
  // The thread that finalizes: the one that ran the atexit hook, else (the
  // hook cleared away) the main thread.
  unsigned long finalizingThread = 0;

  // CPython's own flag too, for a finalization that skipped the hook.
  bool refuses() const {
    return (shuttingDown || interpreterFinalizing()) &&
           PyThread_get_thread_ident() != finalizingThread;
  }

  static bool interpreterFinalizing() {
#if PY_VERSION_HEX >= 0x030D0000
    return Py_IsFinalizing() != 0;
#else
    return _Py_IsFinalizing() != 0;
#endif
  }
};

Gate*& currentGate() {
  static Gate* g = new Gate;
  return g;
}

Gate& gate() {
  return *currentGate();
}

unsigned long mainThread() {
  return py::module_::import("threading").attr("main_thread")().attr("ident").cast<unsigned long>();
}

// In the child the forking thread is the main thread.
void freshGateInForkedChild() {
  currentGate() = new Gate;
  currentGate()->finalizingThread = PyThread_get_thread_ident();
}

[[noreturn]] void parkForGood() {
  for (;;) std::this_thread::sleep_for(std::chrono::hours(24));
}

// The atexit hook: from now on other threads' calls are parked, and the
// ones in flight are waited for (with the GIL released, so that a call
// that ends takes it back and leaves while the interpreter still runs).
void waitForCallsInFlight() {
  Gate& g = gate();
  {
    const std::lock_guard<std::mutex> lock(g.mutex);
    g.shuttingDown = true;
    g.finalizingThread = PyThread_get_thread_ident();
  }
  const py::gil_scoped_release release;
  std::unique_lock<std::mutex> lock(g.mutex);
  g.idle.wait(lock, [&] { return g.inFlight == 0; });
}

}  // namespace

bool GilRelease::available() {
  Gate& g = gate();
  const std::lock_guard<std::mutex> lock(g.mutex);
  return !g.refuses();
}

GilRelease::GilRelease() {
  Gate& g = gate();
  bool refused;
  {
    const std::lock_guard<std::mutex> lock(g.mutex);
    refused = g.refuses();
    if (!refused) ++g.inFlight;
  }
  state_ = PyEval_SaveThread();
  // A new call from another thread while the interpreter shuts down: the
  // thread stops here, as CPython stops a daemon thread that asks for the
  // GIL then.
  if (refused) parkForGood();
}

GilRelease::~GilRelease() {
  Gate& g = gate();
  bool park;
  {
    const std::lock_guard<std::mutex> lock(g.mutex);
    park = g.refuses();
    if (park && --g.inFlight == 0) g.idle.notify_all();
  }
  // The interpreter finalizes in another thread: taking the GIL would end
  // this one mid-destructor. The call is done; the process is ending.
  if (park) parkForGood();
  PyEval_RestoreThread(state_);
  const std::lock_guard<std::mutex> lock(g.mutex);
  if (--g.inFlight == 0) g.idle.notify_all();
}

void registerShutdownWait() {
  gate().finalizingThread = mainThread();
  py::module_::import("atexit").attr("register")(
      py::cpp_function(&waitForCallsInFlight, py::name("_wait_for_calls_in_flight")));
  py::module_::import("os").attr("register_at_fork")(
      py::arg("after_in_child") =
          py::cpp_function(&freshGateInForkedChild, py::name("_fresh_gate_in_forked_child")));
}

}  // namespace pbpr::python
