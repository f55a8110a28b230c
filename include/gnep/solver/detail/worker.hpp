// One persistent worker thread, created at setup. run(fn, ctx, chunks) calls fn(ctx, c, thread)
// for every chunk c in [0, chunks): the caller (thread 0) and the worker (thread 1) claim chunks
// one at a time, so when the worker is not scheduled the caller does them all and never waits
// for more than one chunk in flight. Chunks write only their own outputs, so results do not
// depend on which thread ran what, nor on the thread count. No allocation; a plain std::thread.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

namespace gnep::detail {

class Worker {
 public:
  using Task = void (*)(void* ctx, int chunk, int thread);

  explicit Worker(bool enabled);
  ~Worker();
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;

  bool parallel() const noexcept { return thread_.joinable(); }
  void run(Task fn, void* ctx, int chunks) noexcept;  // chunks <= 65535
  // Lets the worker sleep at once instead of spinning for the next task (end of a solve), so that
  // an idle solver never takes a core from anyone else. The next run() wakes it.
  void park() noexcept { park_.store(true, std::memory_order_relaxed); }

 private:
  void loop() noexcept;
  void claim_loop(std::uint32_t epoch, int thread) noexcept;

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
  std::uint32_t epoch_ = 0;  // caller's side
  Task fn_ = nullptr;        // written by the caller between tasks, read after a successful claim
  void* ctx_ = nullptr;
};

}  // namespace gnep::detail
