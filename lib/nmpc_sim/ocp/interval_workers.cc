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
// ForEach two or three times per Ipopt iteration, 0.1-1 ms apart, and a
// sleeping worker costs a futex wake-up (tens of microseconds on a virtual
// machine). Measured on the quadcopter closed loops (7 interleaved runs):
// callbacks / solve with 100 us, 300 us and 1 ms, DT 22 %, 22 %, 22 %, DS
// 38 %, 36 %, 31 %. The price: during a solve the worker keeps its core busy.
constexpr std::chrono::microseconds kWorkerSpin{1000};

inline void CpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#else
  std::this_thread::yield();
#endif
}

}  // namespace

IntervalWorkers::IntervalWorkers(int num_threads, const std::function<void()>& thread_init) {
  if (num_threads < 1 || num_threads > kMaxThreads)
    throw std::invalid_argument("IntervalWorkers: num_threads must be in 1.." +
                                std::to_string(kMaxThreads) + ", got " +
                                std::to_string(num_threads));
  workers_.reserve(num_threads - 1);
  std::atomic<int> ready{0};
  for (int t = 1; t < num_threads; ++t)
    workers_.emplace_back([this, t, &thread_init, &ready] {
      if (thread_init) thread_init();
      ready.fetch_add(1);  // thread_init and ready are not used after this
      WorkerLoop(t);
    });
  while (ready.load() != num_threads - 1) std::this_thread::yield();
}

IntervalWorkers::~IntervalWorkers() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& w : workers_) w.join();
}

void IntervalWorkers::RunBlock(int thread_index) {
  const long long count = count_, threads = num_threads();
  const int begin = static_cast<int>(thread_index * count / threads);
  const int end = static_cast<int>((thread_index + 1) * count / threads);
  for (int i = begin; i < end; ++i) call_(body_, i);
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
    RunBlock(thread_index);
    unfinished_.fetch_sub(1, std::memory_order_release);
  }
}

void IntervalWorkers::Dispatch(int count, void* body, Call call) {
  count_ = count;
  body_ = body;
  call_ = call;
  unfinished_.store(static_cast<int>(workers_.size()), std::memory_order_relaxed);
  generation_.fetch_add(1);  // publishes count_, body_, call_ and unfinished_
  if (sleeping_.load() > 0) {
    std::lock_guard<std::mutex> lock(mutex_);
    wake_.notify_all();
  }
  std::exception_ptr failure;
  try {
    RunBlock(0);
  } catch (...) {
    failure = std::current_exception();  // rethrown once the workers are done with body
  }
  for (int spins = 0; unfinished_.load(std::memory_order_acquire) != 0; ++spins) {
    if (spins < 4096) CpuRelax();
    else std::this_thread::yield();
  }
  body_ = nullptr;
  if (failure) std::rethrow_exception(failure);
}

}  // namespace nmpc
