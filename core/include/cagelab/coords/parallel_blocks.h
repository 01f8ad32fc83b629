#pragma once
/// Runs a loop over [0, n) in blocks on several threads, with progress and cancellation.
///
/// The calling thread works on blocks too and is the only one that calls `progress`, between two of
/// its blocks; the other threads only check a shared cancel flag between blocks.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "../progress.h"

namespace cagelab {

/// Blocks of rows a coordinate kernel's worker claims at a time (see parallel_blocks).
inline constexpr long kBlocksPerClaim = 16;

/// Number of worker threads for a request: `requested` when positive, else every hardware thread.
inline int resolve_thread_count(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : static_cast<int>(hw);
}

/// Calls `fn(begin, end, worker)` for consecutive blocks [begin, end) of at most `block` items covering
/// [0, n), on `threads` threads (worker 0 is the calling thread). A worker claims up to `per_claim`
/// consecutive blocks at a time: fewer places where two threads write next to each other (a block's
/// last rows and the next block's first rows of a column-major result share cache lines). Claims are
/// kept small enough that every thread gets at least 32 of them, so that the threads still finish
/// together. Returns false when `progress` cancelled; the blocks already claimed are finished, the
/// others never run. An exception thrown by `fn` (e.g. std::bad_alloc) stops the other threads and is
/// rethrown on the calling thread once they have all finished.
template <class Fn>
bool parallel_blocks(long n, long block, int threads, const Progress& progress, Fn&& fn, long per_claim = 1) {
  if (n <= 0) return report(progress, 1.0);
  block = std::max(1L, block);
  const long nblocks = (n + block - 1) / block;
  threads = static_cast<int>(std::max(1L, std::min<long>(resolve_thread_count(threads), nblocks)));
  per_claim = std::max(1L, std::min(per_claim, nblocks / (32L * threads)));
  const long nclaims = (nblocks + per_claim - 1) / per_claim;
  std::atomic<long> next{0};
  std::atomic<long> done{0};
  std::atomic<bool> cancel{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto keep_error = [&] {
    std::lock_guard<std::mutex> lock(error_mutex);
    if (!error) error = std::current_exception();
    cancel.store(true);
  };

  auto work_one = [&](int worker) -> bool {
    const long c = next.fetch_add(1, std::memory_order_relaxed);
    if (c >= nclaims) return false;
    const long b0 = c * per_claim, b1 = std::min(nblocks, b0 + per_claim);
    for (long b = b0; b < b1; ++b) fn(b * block, std::min(n, (b + 1) * block), worker);
    done.fetch_add(b1 - b0, std::memory_order_relaxed);
    return true;
  };

  std::vector<std::thread> pool;
  pool.reserve(static_cast<size_t>(threads - 1));
  for (int t = 1; t < threads; ++t)
    pool.emplace_back([&, t] {
      try {
        while (!cancel.load(std::memory_order_relaxed) && work_one(t)) {
        }
      } catch (...) {
        keep_error();
      }
    });

  using clock = std::chrono::steady_clock;
  auto last = clock::now();
  bool cancelled = !report(progress, 0.0);
  if (cancelled) cancel.store(true);
  try {
    while (!cancelled && !cancel.load(std::memory_order_relaxed) && work_one(0)) {
      const auto now = clock::now();
      if (progress && now - last > std::chrono::milliseconds(30)) {
        last = now;
        if (!progress(static_cast<double>(done.load()) / static_cast<double>(nblocks))) {
          cancelled = true;
          cancel.store(true);
        }
      }
    }
  } catch (...) {
    keep_error();
  }
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  if (!cancelled && !report(progress, 1.0)) cancelled = true;
  return !cancelled;
}

}  // namespace cagelab
