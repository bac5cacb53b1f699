#pragma once
// The library's thread pool (training, and anything else that splits work),
// built so that results are reproducible.
//
// Work is split STATICALLY: a range of n items is cut into P parts,
// part p = [n p / P, n (p + 1) / P), and part p always runs on thread p (the
// caller is thread 0). The partition depends only on n and P, never on
// timing. Reductions (weight gradients, BatchNorm statistics) accumulate
// into one buffer per part and the buffers are summed in part order, so the
// same inputs give bit-identical results at a given thread count. Different
// thread counts cut the sums differently and agree only to rounding.
//
// One caller at a time; a job must not call back into the pool (no nesting).
#include <algorithm>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "midhmi/core/error.hpp"

namespace midhmi {

/// The half-open range [begin, end).
struct IndexRange {
  /// The first index and one past the last.
  ///@{
  std::ptrdiff_t begin = 0, end = 0;
  ///@}
  /// end - begin.
  std::ptrdiff_t size() const noexcept { return end - begin; }
};

/// Part p of `parts` equal parts of [begin, end).
inline IndexRange part_of(std::ptrdiff_t begin, std::ptrdiff_t end, int parts, int p) noexcept {
  const std::ptrdiff_t n = end - begin;
  return {begin + n * p / parts, begin + n * (p + 1) / parts};
}

/// A fixed set of threads that run the parts of a range, the caller among
/// them; the parts are fixed by the range and the thread count, so results
/// are reproducible.
class ThreadPool {
 public:
  /// `threads` >= 1 threads in all: the caller and threads - 1 workers.
  explicit ThreadPool(int threads = 1) : threads_(threads) {
    if (threads < 1) throw ConfigError("ThreadPool needs at least one thread (got " + std::to_string(threads) + ")");
    errors_.resize(std::size_t(threads));
    for (int w = 1; w < threads; ++w) workers_.emplace_back([this, w] { work(w); });
  }
  ~ThreadPool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& t : workers_) t.join();
  }
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  /// Threads in all, the caller included.
  int size() const noexcept { return threads_; }

  /// How many parts a range of n items is cut into: as many as there are
  /// threads, but no part smaller than min_part (so that small work is not
  /// paid for in wake-ups). Depends only on n, min_part and size().
  int parts_for(std::ptrdiff_t n, std::ptrdiff_t min_part) const noexcept {
    const std::ptrdiff_t by_size = std::max<std::ptrdiff_t>(1, n / std::max<std::ptrdiff_t>(1, min_part));
    return int(std::min<std::ptrdiff_t>(threads_, by_size));
  }

  /// Runs f(p) for p = 0 .. parts - 1 (parts <= size()), part p on thread p;
  /// returns when all are done and rethrows the first part's exception.
  void run(int parts, const std::function<void(int)>& f) {
    parts = std::clamp(parts, 1, threads_);
    if (parts == 1) {
      f(0);
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      job_ = &f;
      parts_ = parts;
      pending_ = parts - 1;
      ++generation_;
    }
    wake_.notify_all();
    run_part(0);
    {
      std::unique_lock<std::mutex> lock(mutex_);
      done_.wait(lock, [this] { return pending_ == 0; });
      job_ = nullptr;
    }
    for (int p = 0; p < parts; ++p)
      if (errors_[std::size_t(p)]) {
        auto e = errors_[std::size_t(p)];
        for (auto& x : errors_) x = nullptr;
        std::rethrow_exception(e);
      }
  }

  /// f(p, IndexRange) for the parts_for(end - begin, min_part) static parts of [begin, end).
  template <class F>
  void parallel_for(std::ptrdiff_t begin, std::ptrdiff_t end, std::ptrdiff_t min_part, F&& f) {
    const int parts = parts_for(end - begin, min_part);
    run(parts, [&](int p) { f(p, part_of(begin, end, parts, p)); });
  }

 private:
  void run_part(int p) {
    try {
      (*job_)(p);
    } catch (...) {
      errors_[std::size_t(p)] = std::current_exception();
    }
  }

  void work(int w) {
    std::uint64_t seen = 0;
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      if (w >= parts_) continue;  // not needed this time, and not counted in pending_
      lock.unlock();
      run_part(w);
      lock.lock();
      if (--pending_ == 0) done_.notify_one();
    }
  }

  int threads_;
  std::vector<std::thread> workers_;
  std::vector<std::exception_ptr> errors_;  // one per part, so parts never share a slot
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(int)>* job_ = nullptr;
  int parts_ = 0, pending_ = 0;
  std::uint64_t generation_ = 0;
  bool stop_ = false;
};

/// A pool of one thread: runs everything on the caller, starts no thread.
inline ThreadPool& serial_pool() {
  static ThreadPool pool(1);
  return pool;
}

}  // namespace midhmi
