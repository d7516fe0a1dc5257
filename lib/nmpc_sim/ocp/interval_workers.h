#pragma once
// IntervalWorkers: runs a loop over the horizon's intervals on a fixed set of
// threads, for the transcriptions' per-interval derivative work (the RK4
// step Jacobians and weighted Hessians of different intervals are
// independent; cf. the parallel shooting-node evaluation of acados).
//
// num_threads() threads take part: the calling thread and num_threads() - 1
// workers started once in the constructor and kept for the object's life
// (a transcription is built once per controller, so a solve never starts a
// thread). ForEach(count, body) calls body(i) once for every i in
// [0, count): thread t takes the contiguous block [t count / T, (t+1) count
// / T), and ForEach returns when every block is done. The partition is a
// function of (count, T) only and the body of each index runs on one thread,
// so a body that writes only its own index's outputs gives bit-for-bit the
// same results for any thread count.
//
// Hand-off: an idle worker polls an atomic generation counter for up to 1 ms
// (the calls come one to three per Ipopt iteration, 0.1-1 ms apart; see
// interval_workers.cc for the measurement) and then sleeps on a condition
// variable; the calling thread spins on a counter of unfinished blocks. So
// during a solve a worker keeps its core busy. With num_threads() == 1 there
// are no workers and ForEach is a plain loop.
//
// ForEach does not allocate (the body is passed by reference, not wrapped in
// a std::function). An exception thrown by the body on the calling thread
// is rethrown once the workers are done; one thrown on a worker terminates
// the program (as from any std::thread). The transcriptions' bodies do not
// throw.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

namespace nmpc {

class IntervalWorkers {
 public:
  /// Largest accepted thread count (callers validate against it).
  static constexpr int kMaxThreads = 64;

  /// num_threads in [1, kMaxThreads]; std::invalid_argument otherwise.
  /// thread_init, if given, runs once on each worker as it starts, and the
  /// constructor returns when every worker has run it: for per-thread
  /// workspace such as AD tapes (Plant::PrepareThread), which a worker's
  /// first ForEach would otherwise grow while the caller waits for it. It
  /// must not throw.
  explicit IntervalWorkers(int num_threads = 1,
                           const std::function<void()>& thread_init = nullptr);
  ~IntervalWorkers();
  IntervalWorkers(const IntervalWorkers&) = delete;
  IntervalWorkers& operator=(const IntervalWorkers&) = delete;

  int num_threads() const { return static_cast<int>(workers_.size()) + 1; }

  /// body(i) for i in [0, count) on num_threads() threads (see above).
  template <typename Body>
  void ForEach(int count, Body&& body) {
    if (workers_.empty() || count <= 1) {
      for (int i = 0; i < count; ++i) body(i);
      return;
    }
    using B = std::remove_reference_t<Body>;
    Dispatch(count, const_cast<void*>(static_cast<const void*>(&body)),
             [](void* b, int i) { (*static_cast<B*>(b))(i); });
  }

 private:
  using Call = void (*)(void* body, int index);
  void Dispatch(int count, void* body, Call call);
  void WorkerLoop(int thread_index);
  void RunBlock(int thread_index);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::atomic<std::uint64_t> generation_{0};  // one increment per ForEach
  std::atomic<int> unfinished_{0};             // worker blocks still running
  std::atomic<int> sleeping_{0};               // workers waiting on wake_
  bool stop_ = false;                          // guarded by mutex_
  // The current job (written before generation_ is published).
  int count_ = 0;
  void* body_ = nullptr;
  Call call_ = nullptr;
};

}  // namespace nmpc
