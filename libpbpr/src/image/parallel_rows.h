#pragma once
// parallelFor: cv::parallel_for_ with the happens-before edges that
// ThreadSanitizer cannot see. OpenCV's parallel backend on Debian is TBB,
// whose threads synchronise through TBB's own atomics, which are not
// instrumented: under TSan (make tsan) every write of the caller before the
// loop, or of a worker read after it, looked like a race (the lambda's
// std::function built by the caller and read by a worker, the rows a worker
// wrote and the caller read). In a TSan build each worker acquires what the
// callers released before the loop, and the caller acquires what every
// worker released at its end; the workers share no edge among themselves,
// so two ranges that touch the same memory are still reported. Elsewhere
// it is cv::parallel_for_ itself.

#include <opencv2/core/utility.hpp>

#if defined(__SANITIZE_THREAD__)
#define PBPR_TSAN_ANNOTATIONS 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define PBPR_TSAN_ANNOTATIONS 1
#endif
#endif

#if defined(PBPR_TSAN_ANNOTATIONS)
extern "C" void __tsan_acquire(void* addr);
extern "C" void __tsan_release(void* addr);
#endif

namespace pbpr {

#if defined(PBPR_TSAN_ANNOTATIONS)
namespace detail {
// The token a loop's caller releases and its workers acquire: at a fixed
// address, since a worker cannot read one from the loop's object before it
// has acquired what the caller wrote there (the object's own stack slot
// held an earlier loop's data). Every caller releases it, so a worker is
// ordered after all callers so far: edges TBB's queue also gives.
inline char parallelStart = 0;

template <typename Body>
class AnnotatedLoopBody : public cv::ParallelLoopBody {
 public:
  AnnotatedLoopBody(const Body& body, char* end) : body_(body), end_(end) {}
  // Called by OpenCV's uninstrumented code: the acquire comes before this
  // object's members are read.
  void operator()(const cv::Range& range) const override {
    __tsan_acquire(&parallelStart);
    body_(range);
    __tsan_release(end_);
  }

 private:
  const Body& body_;
  char* end_;
};
}  // namespace detail
#endif

template <typename Body>
void parallelFor(const cv::Range& range, const Body& body) {
#if defined(PBPR_TSAN_ANNOTATIONS)
  char end = 0;
  const detail::AnnotatedLoopBody<Body> annotated(body, &end);
  __tsan_release(&detail::parallelStart);
  cv::parallel_for_(range, annotated);
  __tsan_acquire(&end);
#else
  cv::parallel_for_(range, body);
#endif
}

}  // namespace pbpr
