#pragma once
// One small profiler for every frame: the time of each pass, measured to
// the GPU's completion (glFinish after each pass, so the figures add up to
// the frame but the frame itself runs a little slower: on only when asked,
// EibprSettings::profile).

#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace pbpr {

class PassProfiler {
 public:
  using Clock = std::chrono::steady_clock;
  /// Records into `out` when `enabled`; a disabled profiler waits for
  /// nothing and records nothing.
  PassProfiler(bool enabled, std::vector<std::pair<std::string, double>>& out);
  /// Ends a pass: waits for the GPU, records the time since the last mark
  /// (or since construction) under `name` and returns it; -1 when disabled.
  double mark(const char* name);
  bool enabled() const { return enabled_; }

 private:
  bool enabled_;
  std::vector<std::pair<std::string, double>>& out_;
  Clock::time_point last_;
};

/// Milliseconds from `a` to `b`.
double msBetween(PassProfiler::Clock::time_point a, PassProfiler::Clock::time_point b);

}  // namespace pbpr
