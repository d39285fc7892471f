#pragma once
// A progress line on stderr for a step that blocks (preparing a cloud, the
// first frame): quiet for the first 2 s, then a line every 2 s while it
// runs, and the time it took at the end. Steps under 2 s print nothing.

#include <chrono>
#include <condition_variable>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>

#include "common/timing.h"

namespace pbpr::cli {

class StepProgress {
 public:
  StepProgress(std::string what, bool quiet)
      : what_(std::move(what)), quiet_(quiet), start_(Clock::now()) {
    if (!quiet_) watcher_ = std::thread([this] { watch(); });
  }
  ~StepProgress() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    wake_.notify_all();
    if (watcher_.joinable()) watcher_.join();
    const double s = seconds();
    if (!quiet_ && s > 2.0) std::cerr << "pbpr-batch: " << what_ << ": " << fixed(s) << " s\n";
  }
  StepProgress(const StepProgress&) = delete;
  StepProgress& operator=(const StepProgress&) = delete;

 private:
  using Clock = app::Clock;
  double seconds() const { return app::secondsSince(start_); }
  static std::string fixed(double s) {
    const long tenths = static_cast<long>(s * 10.0 + 0.5);
    return std::to_string(tenths / 10) + "." + std::to_string(tenths % 10);
  }
  void watch() {
    std::unique_lock<std::mutex> lock(mutex_);
    auto next = start_ + std::chrono::seconds(2);
    while (!wake_.wait_until(lock, next, [this] { return done_; })) {
      std::cerr << "pbpr-batch: " << what_ << "... (" << fixed(seconds()) << " s)\n";
      next += std::chrono::seconds(2);
    }
  }

  std::string what_;
  bool quiet_;
  Clock::time_point start_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;
  std::thread watcher_;
};

}  // namespace pbpr::cli
