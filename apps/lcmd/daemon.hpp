// gnep-lcmd's runtime: the LCM thread (receive, decode, check, hand off), the planner thread
// (plan or fall back, publish), and the watchdog (on the planner thread's wake-ups).
#pragma once

#include "config.hpp"
#include "handoff.hpp"
#include "outbound.hpp"

#include <lcm/lcm.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace gnep::lcmd {

struct DaemonCounters {
  std::int64_t received = 0;   // messages on the object list channel
  std::int64_t planned = 0;    // answered with a NORMAL plan
  std::int64_t fallbacks = 0;  // FALLBACK (or ESTOP) trajectories published
  std::int64_t watchdog = 0;   // watchdog firings
  std::int64_t late = 0;       // plans published after their deadline (as DEADLINE_MISSED)
  std::int64_t superseded = 0; // valid lists replaced by a newer one before planning (ERR_OVERLOAD)
  std::int64_t stale_at_take = 0;    // valid lists older than --stale-ms when taken or when planned
  std::int64_t second_publisher = 0; // inputs refused as ERR_SECOND_PUBLISHER
  std::int64_t unreported = 0; // notes overwritten in a full hand-off ring (no status of their own)
  std::int64_t stalls = 0;     // the planner thread found itself not run for longer than stall_ms
  double longest_stall_ms = 0.0;
  std::array<std::int64_t, 128> by_code{};  // statuses published per code
};

class Daemon {
 public:
  // lcm: a provider to share (e.g. memq:// in tests; not owned), or null to create one from
  // config.lcm_url.
  static std::unique_ptr<Daemon> create(const DaemonConfig& config, std::string* error, lcm_t* lcm = nullptr);
  ~Daemon();
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  // Runs the planner thread and the LCM loop (on the calling thread) until `stop` becomes true.
  void run(const std::atomic<bool>& stop);

  // The LCM thread's handler (public for tests and the fuzzer): decode, check, hand off.
  void on_object_list_bytes(const void* data, int size) noexcept;

  DaemonCounters counters() const noexcept;
  lcm_t* lcm() noexcept { return lcm_; }
  const Planner& planner() const noexcept { return *planner_; }
  std::string summary() const;

 private:
  class LcmSink;
  Daemon() = default;
  void planner_loop(const std::atomic<bool>& stop) noexcept;
  void handle(const InputSnapshot& in) noexcept;
  void refuse(const InputNote& in, std::int16_t code, const char* why, bool force_fallback) noexcept;
  void report_superseded(const InputNote& in) noexcept;
  void watch(MonoClock::time_point now) noexcept;
  void remember_ego(const InputSnapshot& in, bool matched, double s, double d) noexcept;
  void count(std::int16_t code) noexcept;

  DaemonConfig config_;
  lcm_t* lcm_ = nullptr;
  bool owns_lcm_ = false;
  lcm_subscription_t* subscription_ = nullptr;
  std::unique_ptr<LcmSink> sink_;
  std::unique_ptr<Publisher> publisher_;
  std::unique_ptr<Planner> planner_;
  std::unique_ptr<HandoffQueue> queue_;
  std::vector<InputNote> notes_;  // planner thread: the notes taken with each wake-up
  // LCM thread only.
  std::unique_ptr<DecodeWorkspace> decode_;
  std::unique_ptr<InputGate> gate_;
  std::unique_ptr<InputSnapshot> staging_;
  // Planner thread only.
  std::unique_ptr<InputSnapshot> current_;
  std::unique_ptr<PlanOutcome> outcome_;
  std::unique_ptr<PlanTrajectory> fallback_;
  std::unique_ptr<PlanTrajectory> prediction_;  // scratch: one published prediction
  bool have_ego_ = false, ego_matched_ = false;
  EgoKinematics ego_;
  double ego_s_ = 0.0, ego_d_ = 0.0;
  std::int64_t ego_utime_ = 0, ego_seq_ = -1, ego_id_ = 0;
  bool have_plan_ = false;
  MonoClock::time_point plan_time_{}, last_valid_{}, last_watchdog_{}, last_wake_{}, last_stall_{};
  double stall_ms_ = 0.0, last_stall_ms_ = 0.0;  // threshold; length of the last stall [ms]
  bool armed_ = false, stalled_ = false;
  std::array<char, 384> text_{};
  std::array<char, 160> note_text_{};
  // Shared counters.
  std::atomic<std::int64_t> received_{0}, planned_{0}, fallbacks_{0}, watchdog_{0}, late_{0}, superseded_{0},
      stale_at_take_{0}, second_publisher_{0}, unreported_{0}, stalls_{0};
  std::atomic<double> longest_stall_ms_{0.0};
  std::array<std::atomic<std::int64_t>, 128> by_code_{};
};

}  // namespace gnep::lcmd
