#include "tracker/core/parallel.h"

#include <tbb/global_control.h>

#include <algorithm>
#include <exception>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#ifndef LEGO_PARALLEL_STD_THREADS
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#endif

namespace lego {
namespace {

int ProcessThreadLimit() {
  const size_t limit =
      tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
  return static_cast<int>(std::min<size_t>(limit, 1 << 16));
}

int ResolveThreadCount(int requested) {
  if (requested == 0 || requested < -1)
    throw std::invalid_argument(
        fmt::format("ParallelRunner: num_threads must be -1 or >= 1, got {}", requested));
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  return requested == -1 ? cores : requested;
}

}  // namespace

#ifdef LEGO_PARALLEL_STD_THREADS

struct ParallelRunner::Impl {
  int threads;
};

ParallelRunner::ParallelRunner(int num_threads)
    : impl_(new Impl{ResolveThreadCount(num_threads)}) {}

int ParallelRunner::MaxConcurrency() const {
  return std::max(1, std::min(impl_->threads, ProcessThreadLimit()));
}

void ParallelRunner::For(int begin, int end, const std::function<void(int, int)>& f) const {
  if (end <= begin) return;
  const int n = end - begin;
  const int chunks = std::min(n, MaxConcurrency());
  if (chunks <= 1) {
    f(begin, end);
    return;
  }
  std::vector<std::exception_ptr> errors(chunks);
  auto run_chunk = [&](int c) {
    const int b = begin + static_cast<int>(static_cast<long long>(n) * c / chunks);
    const int e = begin + static_cast<int>(static_cast<long long>(n) * (c + 1) / chunks);
    try {
      f(b, e);
    } catch (...) {
      errors[c] = std::current_exception();
    }
  };
  std::vector<std::thread> workers;
  workers.reserve(chunks - 1);
  for (int c = 1; c < chunks; ++c) workers.emplace_back(run_chunk, c);
  run_chunk(0);
  for (std::thread& t : workers) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

const char* ParallelRunner::BackendName() { return "std::thread"; }

#else

struct ParallelRunner::Impl {
  int threads;
  tbb::task_arena arena;
  explicit Impl(int t) : threads(t), arena(t) {}
};

ParallelRunner::ParallelRunner(int num_threads)
    : impl_(new Impl(ResolveThreadCount(num_threads))) {}

int ParallelRunner::MaxConcurrency() const {
  return std::max(1, std::min(impl_->arena.max_concurrency(), ProcessThreadLimit()));
}

void ParallelRunner::For(int begin, int end, const std::function<void(int, int)>& f) const {
  if (end <= begin) return;
  if (end - begin == 1 || MaxConcurrency() == 1) {
    f(begin, end);
    return;
  }
  impl_->arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(begin, end),
                      [&](const tbb::blocked_range<int>& r) { f(r.begin(), r.end()); });
  });
}

const char* ParallelRunner::BackendName() { return "tbb"; }

#endif

ParallelRunner::~ParallelRunner() = default;

}  // namespace lego
