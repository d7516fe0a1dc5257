#include "nmpc_sim/ocp/interval_workers.h"

#include <chrono>
#include <exception>
#include <stdexcept>
#include <string>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace nmpc {
namespace {

using Clock = std::chrono::steady_clock;

// How long an idle worker polls before it sleeps. The transcriptions call
// ForEach two or three times per Ipopt iteration, and waking a sleeping
// worker costs a futex wake-up, so the spin outlasts the gap between two
// calls of one solve. The price: during a solve the worker keeps its core
// busy. To try another value, compare the two builds with
// scripts/bench_threads.sh -B (docs/performance.md, "Threads").
constexpr std::chrono::microseconds kWorkerSpin{1000};

inline void CpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#else
  std::this_thread::yield();
#endif
}

// A block word's fields.
constexpr std::uint64_t BlockWord(std::uint32_t generation, int front, int end) {
  return (std::uint64_t{generation} << 32) | (std::uint64_t(front) << 16) | std::uint64_t(end);
}
constexpr std::uint32_t WordGeneration(std::uint64_t word) {
  return static_cast<std::uint32_t>(word >> 32);
}
constexpr int WordFront(std::uint64_t word) { return static_cast<int>((word >> 16) & 0xffff); }
constexpr int WordEnd(std::uint64_t word) { return static_cast<int>(word & 0xffff); }

}  // namespace

IntervalWorkers::IntervalWorkers(int num_threads) {
  if (num_threads < 1 || num_threads > kMaxThreads)
    throw std::invalid_argument("IntervalWorkers: num_threads must be in 1.." +
                                std::to_string(kMaxThreads) + ", got " +
                                std::to_string(num_threads));
  workers_.reserve(num_threads - 1);
  for (int t = 1; t < num_threads; ++t) workers_.emplace_back([this, t] { WorkerLoop(t); });
}

IntervalWorkers::~IntervalWorkers() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& w : workers_) w.join();
}

int IntervalWorkers::RunJob(int thread_index, std::uint32_t generation,
                            std::exception_ptr* failure) {
  const int threads = num_threads();
  int ran = 0;
  for (int s = 0; s < threads; ++s) {
    const bool own = s == 0;  // own block from the front, the others from the back
    std::atomic<std::uint64_t>& word = blocks_[(thread_index + s) % threads].word;
    std::uint64_t w = word.load(std::memory_order_acquire);
    for (;;) {
      if (WordGeneration(w) != generation || WordFront(w) >= WordEnd(w)) break;
      const std::uint64_t claimed = own ? w + (std::uint64_t{1} << 16) : w - 1;
      // Success claims one index of this job; body_, call_ and offset_ stay
      // valid until it is reported finished. Failure reloads w.
      if (!word.compare_exchange_weak(w, claimed, std::memory_order_acquire,
                                      std::memory_order_acquire))
        continue;
      const int index = own ? WordFront(w) : WordEnd(w) - 1;
      ++ran;
      if (failure) {
        try {
          call_(body_, offset_ + index, thread_index);
        } catch (...) {
          if (!*failure) *failure = std::current_exception();
        }
      } else {
        call_(body_, offset_ + index, thread_index);
      }
      w = word.load(std::memory_order_acquire);
    }
  }
  return ran;
}

void IntervalWorkers::WorkerLoop(int thread_index) {
  std::uint64_t seen = 0;
  for (;;) {
    std::uint64_t generation = generation_.load();
    if (generation == seen) {
      const Clock::time_point until = Clock::now() + kWorkerSpin;
      for (int spins = 0; generation == seen; ++spins) {
        CpuRelax();
        generation = generation_.load();
        if ((spins & 63) == 63 && Clock::now() > until) break;
      }
    }
    if (generation == seen) {
      std::unique_lock<std::mutex> lock(mutex_);
      // sleeping_ is raised before the predicate reads generation_, and
      // ForEach publishes generation_ before it reads sleeping_ (both
      // sequentially consistent): either ForEach sees a sleeper and
      // notifies under the mutex, or the predicate sees the new job.
      sleeping_.fetch_add(1);
      wake_.wait(lock, [&] { return stop_ || generation_.load() != seen; });
      sleeping_.fetch_sub(1);
      if (stop_) return;
      generation = generation_.load();
    }
    seen = generation;
    const int ran = RunJob(thread_index, static_cast<std::uint32_t>(generation), nullptr);
    if (ran > 0) finished_.fetch_add(ran, std::memory_order_release);
  }
}

void IntervalWorkers::Dispatch(int offset, int count, void* body, Call call) {
  offset_ = offset;
  body_ = body;
  call_ = call;
  finished_.store(0, std::memory_order_relaxed);
  const int threads = num_threads();
  const auto generation =
      static_cast<std::uint32_t>(generation_.load(std::memory_order_relaxed) + 1);
  for (int t = 0; t < threads; ++t) {
    const int begin = static_cast<int>(static_cast<long long>(t) * count / threads);
    const int end = static_cast<int>(static_cast<long long>(t + 1) * count / threads);
    blocks_[t].word.store(BlockWord(generation, begin, end), std::memory_order_relaxed);
  }
  generation_.fetch_add(1);  // publishes the blocks, body_, call_ and offset_
  if (sleeping_.load() > 0) {
    std::lock_guard<std::mutex> lock(mutex_);
    wake_.notify_all();
  }
  std::exception_ptr failure;
  const int ran = RunJob(0, generation, &failure);
  for (int spins = 0; finished_.load(std::memory_order_acquire) + ran != count; ++spins) {
    if (spins < 4096) CpuRelax();
    else std::this_thread::yield();
  }
  if (failure) std::rethrow_exception(failure);
}

}  // namespace nmpc
