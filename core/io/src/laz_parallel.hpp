#pragma once
// Chunks are independent, so LAZ reading and writing (laz_read.cpp, laz_write.cpp) code them on
// several threads; this is the one small pool both use.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace mapstation::io::detail::laz_file {

// Runs job(i, state) for i in [0, jobs) on up to `threads` threads (0 = one per core), each
// thread with its own default-made `State` that lives across its jobs (e.g. a decode buffer that
// is allocated and faulted in once per thread instead of once per chunk); rethrows the exception
// of the lowest failing job.
template <typename State, typename Job>
void runParallelWith(std::size_t jobs, int threads, Job&& job) {
  std::size_t workers = threads > 0 ? static_cast<std::size_t>(threads) : std::max(1u, std::thread::hardware_concurrency());
  workers = std::max<std::size_t>(1, std::min(workers, jobs));
  std::vector<std::exception_ptr> errors(jobs);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  auto work = [&] {
    State state{};
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= jobs || failed.load()) return;
      try {
        job(i, state);
      } catch (...) {
        errors[i] = std::current_exception();
        failed = true;
      }
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < workers; ++t) pool.emplace_back(work);
  work();
  for (auto& thread : pool) thread.join();
  for (auto& error : errors) {
    if (error) std::rethrow_exception(error);
  }
}

struct NoState {};

// runParallelWith without per-thread state: job(i).
template <typename Job>
void runParallel(std::size_t jobs, int threads, Job&& job) {
  runParallelWith<NoState>(jobs, threads, [&](std::size_t i, NoState&) { job(i); });
}

}  // namespace mapstation::io::detail::laz_file
