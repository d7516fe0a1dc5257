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
// [0, count) and returns when every call is done; a body that takes two
// ints is called as body(i, slot), slot in [0, num_threads()) the running
// thread's (0: the calling thread). One slot is never running two bodies at
// once, so a caller keeps one evaluation workspace per slot (the plant's
// PlantWorkspace, models/plant.h) and the body uses its slot's: workers hold
// no state of their own. Thread t owns the
// contiguous block [t count / T, (t+1) count / T) and runs it from the
// front; a thread that has finished its own block takes the not yet
// started indices of the other blocks from their backs. So an index
// normally stays on the same thread from call to call (and its workspace in
// that core's cache), and the caller never waits for a worker that starts
// late or is descheduled, only for the indices already running (the
// hand-off's effect on the closed loops: docs/performance.md, "Threads"). Each
// index runs on exactly one thread, so a body whose outputs depend only on
// its index (and that writes only its own index's outputs) gives
// bit-for-bit the same results for any thread count and any interleaving.
//
// Hand-off: each block is one atomic word (the job's generation, the next
// index from the front, the end from the back); an index is claimed by a
// compare-and-swap on it, which fails for a stale job, so a worker that sees
// a job late never runs an index of the next one. An idle worker polls the
// generation for a while (interval_workers.cc: kWorkerSpin) and then sleeps
// on a condition variable; the calling thread spins on a
// count of finished indices. So during a solve a worker keeps its core
// busy. With num_threads() == 1 there are no workers and ForEach is a plain
// loop.
//
// ForEach does not allocate (the body is passed by reference, not wrapped in
// a std::function). An exception thrown by the body on the calling thread
// is rethrown once every index is done (the others still run); one thrown
// on a worker terminates the program (as from any std::thread). The
// transcriptions' bodies do not throw.

#include <algorithm>
#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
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
  explicit IntervalWorkers(int num_threads = 1);
  ~IntervalWorkers();
  IntervalWorkers(const IntervalWorkers&) = delete;
  IntervalWorkers& operator=(const IntervalWorkers&) = delete;

  int num_threads() const { return static_cast<int>(workers_.size()) + 1; }

  /// body(i), or body(i, slot), for i in [0, count) on num_threads()
  /// threads (see above).
  template <typename Body>
  void ForEach(int count, Body&& body) {
    using B = std::remove_reference_t<Body>;
    if (workers_.empty() || count <= 1) {
      for (int i = 0; i < count; ++i) Run(body, i, 0);
      return;
    }
    for (int offset = 0; offset < count; offset += kMaxJobCount)
      Dispatch(offset, std::min(count - offset, kMaxJobCount),
               const_cast<void*>(static_cast<const void*>(&body)),
               [](void* b, int i, int slot) { Run(*static_cast<B*>(b), i, slot); });
  }

 private:
  using Call = void (*)(void* body, int index, int slot);
  template <typename B>
  static void Run(B& body, int index, int slot) {
    if constexpr (std::is_invocable_v<B&, int, int>) body(index, slot);
    else body(index);
  }
  // A job has at most kMaxJobCount indices (ForEach splits longer loops).
  static constexpr int kMaxJobCount = 0xffff;
  void Dispatch(int offset, int count, void* body, Call call);
  void WorkerLoop(int thread_index);
  // Runs thread t's share of the job `generation`: its own block from the
  // front, then the others' remaining indices from their backs. Returns the
  // number of indices run; a throwing body is counted and its exception
  // kept in *failure (null: it propagates).
  int RunJob(int thread_index, std::uint32_t generation, std::exception_ptr* failure);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::atomic<std::uint64_t> generation_{0};  // one increment per job
  std::atomic<int> finished_{0};              // indices of the current job done
  std::atomic<int> sleeping_{0};              // workers waiting on wake_
  bool stop_ = false;                         // guarded by mutex_
  // Per thread: its block's word, generation (bits 32-63), next index from
  // the front (16-31), end (0-15); a cache line each.
  struct alignas(64) Block {
    std::atomic<std::uint64_t> word{0};
  };
  std::array<Block, kMaxThreads> blocks_;
  // The current job (written before generation_ is published; read by a
  // thread only while it holds a claimed index of the job).
  int offset_ = 0;
  void* body_ = nullptr;
  Call call_ = nullptr;
};

}  // namespace nmpc
