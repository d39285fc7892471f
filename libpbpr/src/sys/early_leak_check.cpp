// LeakSanitizer's leak check, run while oneTBB's workers are still parked
// (compiled into the library of the ASan tree only, PBPR_SANITIZE=address).
//
// LSan checks for leaks from an exit handler that the ASan runtime
// registers before any library starts, so it runs last. By then oneTBB
// (OpenCV's parallel_for_ runs on it) has asked its workers to end without
// waiting for them (only tbb::finalize waits, and OpenCV does not call
// it), and LSan's tracer stops and reads threads that are half torn
// down: now and then it dies with "Tracer caught signal 11" after every
// test of the binary passed.
// This handler is registered when the library starts, after libtbb has, so
// it runs before oneTBB's clean-up and after the program's own statics
// (the GL contexts of the test binaries among them) are gone: the check
// sees the same reachable memory, and threads that are asleep.
// LSan runs its check once: the runtime's own handler then does nothing.
// With detect_leaks=0 (the Python tests) the call does nothing either.
#include <sanitizer/lsan_interface.h>

#include <cstdlib>

namespace {

void leakCheckNow() { __lsan_do_leak_check(); }

[[maybe_unused]] const int registered = std::atexit(leakCheckNow);

}  // namespace
