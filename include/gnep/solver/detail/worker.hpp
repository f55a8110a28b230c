// One persistent worker thread, created at setup. run(fn, ctx, chunks) calls fn(ctx, c, thread)
// for every chunk c in [0, chunks): the caller (thread 0) and the worker (thread 1) claim chunks
// one at a time, so when the worker is not scheduled the caller does them all and never waits
// for more than one chunk in flight. Chunks write only their own outputs, so results do not
// depend on which thread ran what, nor on the thread count. No allocation; a plain std::thread.
//
// A worker descheduled while it holds a chunk (its core taken by another process) would make the
// caller wait for a time slice (ms). The caller, waiting, reads the worker's CPU clock: when it
// made no progress for 10 µs, the caller moves it onto its own core (and yields it that core),
// then runs the rest of the solve, and the next `solves_alone_after_stall` solves, alone (a core
// once contended is likely to be again). At most one such wait per stall, bounded by the rest of
// the chunk plus a migration when the caller's core has nothing else to run. A worker that
// stalls again in the first solve it rejoins doubles the solves run alone (up to
// kMaxSolvesAlone); a solve in which it ran chunks and did not stall resets them: under a
// stress that lasts, stalled solves are O(log) of the solves, far below the 1 % a p99 sees.
//
// Adaptive (the solvers' default): the caller measures each solve's time per chunk, with the
// worker and alone (an exponential average of each), runs the next solves the faster way, and
// every kProbeEvery-th solve the other way (to see a change): where waking the worker costs more
// than it brings (short solves, a busy second core), the two-thread solve is the one-thread
// solve but in < 1 % of solves.
//
// Scheduling: by default the worker has its creator's policy and priority; set_fifo(p) makes it
// SCHED_FIFO at priority p (then no SCHED_OTHER process can take its core while it works).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

namespace gnep::detail {

class Worker {
 public:
  using Task = void (*)(void* ctx, int chunk, int thread);

  static constexpr int kSolvesAloneAfterStall = 64;
  static constexpr int kMaxSolvesAlone = 4096;  // the doubling's cap
  static constexpr int kProbeEvery = 512;  // adaptive: a solve the other way, this often (0.2 %)
  static constexpr int kWarmSolves = 8;    // adaptive: solves of each way before choosing
  explicit Worker(bool enabled, int solves_alone_after_stall = kSolvesAloneAfterStall, bool adaptive = false);
  ~Worker();
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;

  bool parallel() const noexcept { return thread_.joinable(); }
  // Setup: the worker thread to SCHED_FIFO at `priority` (1..99). Returns 0 or the errno
  // (EPERM without CAP_SYS_NICE or an RLIMIT_RTPRIO >= priority; ENOSYS off Linux or without a
  // worker), the thread's scheduling then unchanged.
  int set_fifo(int priority) noexcept;
  void run(Task fn, void* ctx, int chunks) noexcept;  // chunks <= 65535
  // End of a solve: lets the worker sleep at once instead of spinning for the next task, so that
  // an idle solver never takes a core from anyone else; after a stall, counts down the solves
  // run alone. The next run() wakes it.
  void park() noexcept;
  // Caller's side, for tests and diagnostics: stalls seen since construction, and whether the
  // caller runs alone (the rest of this solve, or a following one).
  int stalls() const noexcept { return stalls_.load(std::memory_order_relaxed); }
  bool disabled() const noexcept { return disabled_; }
  // Chunks the worker thread ran since construction (read between tasks), and solves the
  // caller ran alone after a stall; the solves a next stall would run alone.
  std::int64_t worker_chunks() const noexcept { return worker_chunks_.load(std::memory_order_relaxed); }
  std::int64_t solves_alone() const noexcept { return solves_alone_count_; }
  int next_alone() const noexcept { return next_alone_; }
  // Adaptive: the next solve runs alone because that measured faster; the averages [ns/chunk].
  bool alone_by_choice() const noexcept { return alone_by_choice_; }
  double ns_per_chunk(bool with_worker) const noexcept { return ns_[with_worker ? 1 : 0]; }
  int measured(bool with_worker) const noexcept { return measured_[with_worker ? 1 : 0]; }
  std::int64_t solves_by_choice() const noexcept { return solves_by_choice_; }

  // Test hook: when set, the worker thread calls it before every chunk it runs (a sleep there
  // stalls the worker as a preemption would). Not for production code; nullptr by default.
  static std::atomic<void (*)(int chunk)> test_stall_hook;

 private:
  void loop() noexcept;
  void claim_loop(std::uint32_t epoch, int thread) noexcept;
  void wait_for_worker(int chunks) noexcept;
  void block_until_done(int chunks) noexcept;
  bool move_worker_here(int cpu) noexcept;  // false if the platform cannot

  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_cv_;  // the caller, blocked until the worker's chunk is done
  // Claim word: epoch (32 bits) | chunk count (16) | next chunk (16).
  std::atomic<std::uint64_t> claim_{0};
  std::atomic<int> done_{0};
  std::atomic<std::uint32_t> posted_{0};
  std::atomic<bool> sleeping_{false};
  std::atomic<bool> stop_{false};
  std::atomic<bool> park_{false};
  std::atomic<bool> caller_blocked_{false};
  std::atomic<bool> moved_{false};  // the caller pinned the worker to its core; the worker undoes it
  std::atomic<int> stalls_{0};      // written by the caller; atomic so that a test hook may poll it
  std::atomic<int> worker_cpu_{-1};  // the CPU the worker last claimed a chunk on
  std::atomic<int> keep_off_cpu_{-1};  // the caller's CPU at its last run(); the worker's mask excludes it
  int only_cpu_ = -1;  // the one CPU of the creator's mask, -1 if several (or unknown)
  std::atomic<std::int64_t> worker_chunks_{0};  // written by the worker only
  std::uint32_t epoch_ = 0;  // caller's side
  bool disabled_ = false;    // caller's side: the worker stalled in this solve or a recent one
  int off_solves_ = 0;       // caller's side: solves still to run alone after this one
  int solves_alone_;          // after a stall, after a solve the worker did well in
  int next_alone_;            // caller's side: solves alone after the next stall (doubling)
  bool stalled_now_ = false;  // caller's side: a stall in this solve
  std::int64_t chunks_mark_ = 0;         // caller's side: worker_chunks_ at the end of the last solve
  std::int64_t solves_alone_count_ = 0;  // caller's side
  // Adaptive, caller's side: this solve's start and chunks, the averages, the choice.
  bool adaptive_;
  bool in_solve_ = false;
  bool alone_by_choice_ = false;
  std::chrono::steady_clock::time_point solve_start_{};
  std::int64_t solve_chunks_ = 0;
  double ns_[2] = {0.0, 0.0};  // [0] alone, [1] with the worker
  int measured_[2] = {0, 0};
  int since_probe_ = 0;
  std::int64_t solves_by_choice_ = 0;
  Task fn_ = nullptr;        // written by the caller between tasks, read after a successful claim
  void* ctx_ = nullptr;
};

}  // namespace gnep::detail
