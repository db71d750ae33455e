#pragma once
// Data-parallel loops over an index range, on a bounded number of threads.
//
// Guarantees, whichever backend is built:
// - every index of [begin, end) is passed to exactly one call f(b, e) with
//   b <= index < e, and For returns after every call has returned (the calls
//   happen-before the return);
// - a range of one index, or a runner of one thread, runs inline on the
//   caller (no thread is woken for it);
// - an exception thrown by f reaches the caller of For (the first one, when
//   several chunks throw).
// Results must not depend on how the range is cut: callers key their random
// streams by index (pbrt-style), never by chunk or thread.
//
// Backends. The default is oneTBB (a task arena of the runner's size, work
// stealing). The ThreadSanitizer build (LEGO_TSAN) uses std::thread, created
// and joined per call, because Debian's oneTBB is not instrumented and TSan
// cannot see its fork and join edges; with std::thread it sees every edge, so
// a TSan report there is a race in the project's code.

#include <functional>
#include <memory>

namespace lego {

class ParallelRunner {
 public:
  // num_threads: -1 for every core; otherwise >= 1. The process-wide limit
  // set by `-j` (tbb::global_control) caps it in both backends.
  explicit ParallelRunner(int num_threads = -1);
  ~ParallelRunner();
  ParallelRunner(const ParallelRunner&) = delete;
  ParallelRunner& operator=(const ParallelRunner&) = delete;

  // The number of threads a call of For may use (the caller's included).
  int MaxConcurrency() const;

  void For(int begin, int end, const std::function<void(int, int)>& f) const;

  // Which backend this build uses: "tbb" or "std::thread".
  static const char* BackendName();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lego
