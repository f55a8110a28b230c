#include "gnep/solver/detail/worker.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define GNEP_PAUSE() _mm_pause()
#else
#define GNEP_PAUSE() std::this_thread::yield()
#endif

namespace gnep::detail {

namespace {
constexpr int kSpinBeforeSleep = 1 << 12;  // the worker spins this many pauses (~0.1 ms) before blocking
constexpr int kSpinBeforeYield = 1 << 10;  // the caller yields its core after this many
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
    done_.fetch_add(1, std::memory_order_release);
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
  int spins = 0;
  while (done_.load(std::memory_order_acquire) != chunks) {
    if (++spins < kSpinBeforeYield) {
      GNEP_PAUSE();
    } else {
      std::this_thread::yield();
    }
  }
}

void Worker::loop() noexcept {
  std::uint32_t seen = 0;
  for (;;) {
    int spins = 0;
    while (posted_.load(std::memory_order_acquire) == seen && !stop_.load(std::memory_order_relaxed)) {
      if (++spins < kSpinBeforeSleep && !park_.load(std::memory_order_relaxed)) {
        GNEP_PAUSE();
        continue;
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
