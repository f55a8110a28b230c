#include "gnep/solver/detail/worker.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>

#if defined(__linux__)
#include <pthread.h>
#include <sched.h>
#include <time.h>
#endif

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define GNEP_PAUSE() _mm_pause()
#else
#define GNEP_PAUSE() std::this_thread::yield()
#endif

namespace gnep::detail {

namespace {
// Waiting threads pause a few times, then yield: on a core shared with the other thread of the
// solve (or any other process), sched_yield hands the core over at once, where a pause loop would
// hold it until the end of its time slice. Uncontended, a yield is a cheap system call.
constexpr int kPausesBeforeYield = 64;
constexpr auto kSpinBeforeSleep = std::chrono::microseconds(100);  // the worker then blocks
// The caller, waiting for the worker's chunk: every kStallCheck it reads the worker's CPU clock;
// less than a quarter of that interval of progress is a stall (preempted, or blocked). A running
// chunk is waited for by pausing (worker on another core) or yielding (on the caller's), and
// after kYieldBeforeBlock by blocking.
constexpr auto kStallCheck = std::chrono::microseconds(10);
constexpr auto kStallWithoutClock = std::chrono::microseconds(50);  // where the clock cannot be read
constexpr auto kYieldBeforeBlock = std::chrono::microseconds(200);

// The CPU the calling thread runs on, -1 if unknown (vDSO on Linux: tens of ns).
int current_cpu() noexcept {
#if defined(__linux__)
  return sched_getcpu();
#else
  return -1;
#endif
}

// A thread's CPU time [ns], -1 if it cannot be read.
std::int64_t cpu_time_ns(std::thread& t) noexcept {
#if defined(__linux__)
  clockid_t id;
  if (pthread_getcpuclockid(t.native_handle(), &id) != 0) return -1;
  timespec ts;
  if (clock_gettime(id, &ts) != 0) return -1;
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
#else
  (void)t;
  return -1;
#endif
}
}  // namespace

std::atomic<void (*)(int)> Worker::test_stall_hook{nullptr};

Worker::Worker(bool enabled, int solves_alone_after_stall, bool adaptive)
    : solves_alone_(solves_alone_after_stall), next_alone_(solves_alone_after_stall), adaptive_(adaptive && enabled) {
#if defined(__linux__)
  cpu_set_t own;  // the creator's mask, which the worker inherits
  if (sched_getaffinity(0, sizeof own, &own) == 0 && CPU_COUNT(&own) == 1)
    for (int c = 0; c < CPU_SETSIZE; ++c)
      if (CPU_ISSET(c, &own)) only_cpu_ = c;
#endif
  if (enabled) thread_ = std::thread([this] { loop(); });
}

int Worker::set_fifo(int priority) noexcept {
#if defined(__linux__)
  if (!thread_.joinable()) return ENOSYS;
  sched_param p{};
  p.sched_priority = priority;
  return pthread_setschedparam(thread_.native_handle(), SCHED_FIFO, &p);
#else
  (void)priority;
  return ENOSYS;
#endif
}

// End of a solve. After a stall, counts the solves run alone down; a solve in which the worker
// ran chunks without stalling resets the next stall's solves alone to the base.
void Worker::park() noexcept {
  park_.store(true, std::memory_order_relaxed);
  const std::int64_t chunks = worker_chunks_.load(std::memory_order_relaxed);
  if (adaptive_ && in_solve_ && solve_chunks_ > 0) {  // a stalled solve counts as one with the worker
    const int way = alone_by_choice_ || (disabled_ && !stalled_now_) ? 0 : 1;
    const double x = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - solve_start_).count() /
                     static_cast<double>(solve_chunks_);
    ns_[way] = measured_[way] == 0 ? x : ns_[way] + (x - ns_[way]) / 8.0;
    ++measured_[way];
  }
  if (alone_by_choice_ && in_solve_) ++solves_by_choice_;
  in_solve_ = false;
  solve_chunks_ = 0;
  if (adaptive_) {  // the next solve's way: measure both first, then the faster, probing the other
    if (measured_[1] < kWarmSolves) {
      alone_by_choice_ = false;
    } else if (measured_[0] < kWarmSolves) {
      alone_by_choice_ = true;
    } else {
      const bool alone_faster = ns_[0] <= ns_[1];
      alone_by_choice_ = ++since_probe_ >= kProbeEvery ? !alone_faster : alone_faster;
      if (since_probe_ >= kProbeEvery) since_probe_ = 0;
    }
  }
  if (disabled_) {
    if (!stalled_now_) ++solves_alone_count_;
    if (off_solves_-- <= 0) disabled_ = false;
  } else if (chunks != chunks_mark_) {
    next_alone_ = solves_alone_;
  }
  chunks_mark_ = chunks;
  stalled_now_ = false;
}

Worker::~Worker() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_.store(true);
  }
  wake_.notify_one();
  thread_.join();
}

void Worker::claim_loop(std::uint32_t epoch, int thread) noexcept {
  for (;;) {
    std::uint64_t cur = claim_.load(std::memory_order_acquire);
    int chunk = -1;
    for (;;) {
      if (static_cast<std::uint32_t>(cur >> 32) != epoch) return;  // that task is over
      const auto count = static_cast<int>((cur >> 16) & 0xffffu), next = static_cast<int>(cur & 0xffffu);
      if (next >= count) return;
      if (claim_.compare_exchange_weak(cur, cur + 1, std::memory_order_acq_rel, std::memory_order_acquire)) {
        chunk = next;
        break;
      }
    }
    // A claimed chunk keeps the task open, so fn_ and ctx_ are this task's.
    if (thread != 0) {
      worker_cpu_.store(current_cpu(), std::memory_order_relaxed);
      if (auto* hook = test_stall_hook.load(std::memory_order_relaxed)) hook(chunk);
    }
    fn_(ctx_, chunk, thread);
    if (thread != 0) worker_chunks_.store(worker_chunks_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    done_.fetch_add(1);  // seq_cst: ordered before the caller_blocked_ load
    if (thread != 0 && caller_blocked_.load()) {
      { std::lock_guard<std::mutex> lock(mutex_); }
      done_cv_.notify_one();
    }
  }
}

void Worker::run(Task fn, void* ctx, int chunks) noexcept {
  if (chunks <= 0) return;
  if (adaptive_) {
    if (!in_solve_) {
      in_solve_ = true;
      solve_start_ = std::chrono::steady_clock::now();
    }
    solve_chunks_ += chunks;
  }
  if (!thread_.joinable() || disabled_ || alone_by_choice_) {
    for (int c = 0; c < chunks; ++c) fn(ctx, c, 0);
    return;
  }
  // The worker keeps off the caller's CPU (it applies that itself, when the CPU changed); a
  // caller on the only CPU the worker may use runs alone: two threads there cannot be faster.
  const int here = current_cpu();
  if (here >= 0 && here != keep_off_cpu_.load(std::memory_order_relaxed)) keep_off_cpu_.store(here, std::memory_order_relaxed);
  if (here >= 0 && here == only_cpu_) {
    for (int c = 0; c < chunks; ++c) fn(ctx, c, 0);
    return;
  }
  fn_ = fn;
  ctx_ = ctx;
  park_.store(false, std::memory_order_relaxed);
  done_.store(0, std::memory_order_relaxed);
  const std::uint32_t epoch = ++epoch_;
  claim_.store((static_cast<std::uint64_t>(epoch) << 32) | (static_cast<std::uint64_t>(chunks & 0xffff) << 16));
  posted_.store(epoch);  // seq_cst: ordered before the sleeping_ load below
  if (sleeping_.load()) {
    // Through the mutex (a worker between its predicate check and its wait sees posted_ or gets
    // the notify), notified after unlocking: the woken worker does not block on the mutex again,
    // which would cost the caller a second wake-up.
    { std::lock_guard<std::mutex> lock(mutex_); }
    wake_.notify_one();
  }
  claim_loop(epoch, 0);
  if (done_.load(std::memory_order_acquire) != chunks) wait_for_worker(chunks);
}

// The worker holds a chunk. While its CPU clock shows it running, the caller pauses (on another
// core) or yields (on this one: a yield would hand this core to any other process for a time
// slice). Stalled, the worker is moved onto this core and given it (the caller yields), and the
// caller runs the rest of this solve and the next next_alone_ ones alone (doubled for the next stall).
void Worker::wait_for_worker(int chunks) noexcept {
  using Clock = std::chrono::steady_clock;
  for (int spins = 0; spins < kPausesBeforeYield; ++spins) {
    if (done_.load(std::memory_order_acquire) == chunks) return;
    GNEP_PAUSE();
  }
  const int here = current_cpu();
  const auto since = Clock::now();
  auto mark = since;
  std::int64_t cpu_mark = cpu_time_ns(thread_);
  const std::int64_t cpu_since = cpu_mark;
  bool stalled = false;
  while (done_.load(std::memory_order_acquire) != chunks) {
    const auto now = Clock::now();
    const bool to_block = now - since >= kYieldBeforeBlock;
    // Checked every kStallCheck, and always before blocking: a stall is less than a quarter of
    // progress over the last interval or over the whole wait (a worker woken now and then while
    // descheduled shows progress in a short interval, never over the wait).
    if (!stalled && (now - mark >= kStallCheck || to_block)) {
      const std::int64_t cpu = cpu_time_ns(thread_);
      const std::int64_t wall = std::chrono::duration_cast<std::chrono::nanoseconds>(now - mark).count();
      const std::int64_t wall_since = std::chrono::duration_cast<std::chrono::nanoseconds>(now - since).count();
      stalled = cpu < 0 || cpu_mark < 0 ? now - since >= kStallWithoutClock
                                        : cpu - cpu_mark < wall / 4 || cpu - cpu_since < wall_since / 4;
      if (stalled) {
        stalls_.fetch_add(1, std::memory_order_relaxed);
        disabled_ = true;
        stalled_now_ = true;
        off_solves_ = next_alone_;
        next_alone_ = std::min(std::max(2 * next_alone_, solves_alone_), std::max(kMaxSolvesAlone, solves_alone_));
        park_.store(true, std::memory_order_relaxed);  // it sleeps after its chunk
        if (here < 0 || worker_cpu_.load(std::memory_order_relaxed) != here) move_worker_here(here);
      }
      cpu_mark = cpu;
      mark = now;
    }
    if (to_block) {  // a long chunk: sleep until it is done
      block_until_done(chunks);
      return;
    }
    if (stalled || here < 0 || worker_cpu_.load(std::memory_order_relaxed) == here)
      std::this_thread::yield();
    else
      GNEP_PAUSE();
  }
}

void Worker::block_until_done(int chunks) noexcept {
  std::unique_lock<std::mutex> lock(mutex_);
  caller_blocked_.store(true);
  done_cv_.wait(lock, [&] { return done_.load() == chunks; });
  caller_blocked_.store(false);
}

// Pins the worker to the caller's current CPU: a descheduled worker is queued there at once (the
// kernel's load balancing would not move a task that just ran). The worker restores its own mask
// before it next sleeps or after it wakes.
bool Worker::move_worker_here(int cpu) noexcept {
#if defined(__linux__)
  if (cpu < 0 || cpu >= CPU_SETSIZE) return false;
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(cpu, &one);
  if (pthread_setaffinity_np(thread_.native_handle(), sizeof one, &one) != 0) return false;
  moved_.store(true);
  return true;
#else
  (void)cpu;
  return false;
#endif
}

void Worker::loop() noexcept {
#if defined(__linux__)
  cpu_set_t own;  // the mask this thread was created with (its creator's)
  const bool have_own = sched_getaffinity(0, sizeof own, &own) == 0;
  int applied_off = -1;  // the caller's CPU this thread's mask excludes
  // Its own mask without the caller's CPU (where that leaves one): woken there, it would preempt
  // the caller. After a stall move, back to that mask.
  const auto restore_mask = [&] {
    const int off = keep_off_cpu_.load(std::memory_order_relaxed);
    const bool moved = moved_.load(std::memory_order_relaxed) && moved_.exchange(false);
    if (!have_own || (!moved && off == applied_off)) return;
    cpu_set_t m = own;
    if (off >= 0 && off < CPU_SETSIZE && CPU_ISSET(off, &m) && CPU_COUNT(&m) > 1) CPU_CLR(off, &m);
    sched_setaffinity(0, sizeof m, &m);
    applied_off = off;
  };
#else
  const auto restore_mask = [] {};
#endif
  std::uint32_t seen = 0;
  for (;;) {
    restore_mask();
    int spins = 0;
    const auto idle_since = std::chrono::steady_clock::now();
    while (posted_.load(std::memory_order_acquire) == seen && !stop_.load(std::memory_order_relaxed)) {
      if (!park_.load(std::memory_order_relaxed)) {
        if (++spins < kPausesBeforeYield) {
          GNEP_PAUSE();
          continue;
        }
        if (std::chrono::steady_clock::now() - idle_since < kSpinBeforeSleep) {
          std::this_thread::yield();
          continue;
        }
      }
      {
        std::unique_lock<std::mutex> lock(mutex_);
        sleeping_.store(true);
        wake_.wait(lock, [&] { return posted_.load() != seen || stop_.load(); });
        sleeping_.store(false);
      }
      restore_mask();
      spins = 0;
    }
    if (stop_.load()) return;
    seen = posted_.load(std::memory_order_acquire);
    restore_mask();  // the caller's CPU of this task (stored before posted_)
    claim_loop(seen, 1);
  }
}

}  // namespace gnep::detail
