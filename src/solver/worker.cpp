#include "gnep/solver/detail/worker.hpp"

#include <chrono>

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
constexpr auto kYieldBeforeBlock = std::chrono::microseconds(20);  // the caller, waiting for a chunk
}  // namespace

Worker::Worker(bool enabled) {
  if (enabled) thread_ = std::thread([this] { loop(); });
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
    fn_(ctx_, chunk, thread);
    done_.fetch_add(1);  // seq_cst: ordered before the caller_blocked_ load
    if (thread != 0 && caller_blocked_.load()) {
      std::lock_guard<std::mutex> lock(mutex_);
      done_cv_.notify_one();
    }
  }
}

void Worker::run(Task fn, void* ctx, int chunks) noexcept {
  if (chunks <= 0) return;
  if (!thread_.joinable()) {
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
    std::lock_guard<std::mutex> lock(mutex_);
    wake_.notify_one();
  }
  claim_loop(epoch, 0);
  // The worker holds a chunk. Pause, then yield (its core may be ours), then block: an idle core
  // lets the kernel move a worker that another process preempted onto it.
  int spins = 0;
  const auto since = std::chrono::steady_clock::now();
  while (done_.load(std::memory_order_acquire) != chunks) {
    if (++spins < kPausesBeforeYield) {
      GNEP_PAUSE();
    } else if (std::chrono::steady_clock::now() - since < kYieldBeforeBlock) {
      std::this_thread::yield();
    } else {
      std::unique_lock<std::mutex> lock(mutex_);
      caller_blocked_.store(true);
      done_cv_.wait(lock, [&] { return done_.load() == chunks; });
      caller_blocked_.store(false);
    }
  }
}

void Worker::loop() noexcept {
  std::uint32_t seen = 0;
  for (;;) {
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
      std::unique_lock<std::mutex> lock(mutex_);
      sleeping_.store(true);
      wake_.wait(lock, [&] { return posted_.load() != seen || stop_.load(); });
      sleeping_.store(false);
      spins = 0;
    }
    if (stop_.load()) return;
    seen = posted_.load(std::memory_order_acquire);
    claim_loop(seen, 1);
  }
}

}  // namespace gnep::detail
