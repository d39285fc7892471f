#include "passes/profiler.h"

#include "gl/state.h"

namespace pbpr {

PassProfiler::PassProfiler(bool enabled, std::vector<std::pair<std::string, double>>& out)
    : enabled_(enabled), out_(out), last_(Clock::now()) {}

double PassProfiler::mark(const char* name) {
  if (!enabled_) return -1.0;
  gl::finish();
  const Clock::time_point now = Clock::now();
  const double ms = msBetween(last_, now);
  out_.emplace_back(name, ms);
  last_ = now;
  return ms;
}

double msBetween(PassProfiler::Clock::time_point a, PassProfiler::Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

}  // namespace pbpr
