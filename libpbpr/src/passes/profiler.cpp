#include "passes/profiler.h"

#include "gl/state.h"

namespace pbpr {

PassProfiler::PassProfiler(bool enabled, std::vector<std::pair<std::string, double>>& out)
    : enabled_(enabled), out_(out), last_(Clock::now()) {}

void PassProfiler::mark(const char* name) {
  if (!enabled_) return;
  gl::finish();
  const Clock::time_point now = Clock::now();
  out_.emplace_back(name, msBetween(last_, now));
  last_ = now;
}

double msBetween(PassProfiler::Clock::time_point a, PassProfiler::Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

}  // namespace pbpr
