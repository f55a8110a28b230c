// Publishing: trajectories and statuses are copied into reused LCM messages and encoded into
// buffers sized once for the largest message; the bytes go to a sink (LCM, or a test's).
#pragma once

#include "plan_types.hpp"

#include <gnep_lcm/planner_status_t.hpp>
#include <gnep_lcm/trajectory_t.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace gnep::lcmd {

class PublishSink {
 public:
  virtual ~PublishSink() = default;
  // Returns 0 on success.
  virtual int publish(const char* channel, const void* data, int size) noexcept = 0;
};

struct StatusFields {
  std::int64_t source_seq = -1;
  std::int64_t source_utime = 0;
  std::int16_t code = 0;
  const char* message = "";
  std::int8_t trajectory_type = -1;  // TYPE_* published with it, -1: none
  double solve_ms = 0.0, cycle_ms = 0.0;
  double j_exact = 0.0;
  std::int64_t evaluations = 0;
  std::int64_t opponent_id = -1;
  int num_objects = 0, num_conflicting = 0;
};

class Publisher {
 public:
  static constexpr int kMaxMessageChars = 255;
  Publisher(PublishSink& sink, std::string trajectory_channel, std::string prediction_channel,
            std::string status_channel);

  // Each returns true when the sink took the bytes. Never allocate.
  bool publish_trajectory(const PlanTrajectory& plan) noexcept;  // on the trajectory channel
  bool publish_prediction(const PlanTrajectory& plan) noexcept;  // on the prediction channel
  bool publish_status(const StatusFields& status) noexcept;

  std::int64_t published() const noexcept { return published_; }
  std::int64_t failures() const noexcept { return failures_; }

 private:
  bool send_trajectory(const char* channel, std::int64_t& seq, const PlanTrajectory& plan) noexcept;
  PublishSink& sink_;
  std::string trajectory_channel_, prediction_channel_, status_channel_;
  gnep_lcm::trajectory_t trajectory_;
  gnep_lcm::planner_status_t status_;
  std::vector<std::uint8_t> trajectory_buffer_, status_buffer_;
  std::int64_t trajectory_seq_ = 0, prediction_seq_ = 0;
  std::int64_t published_ = 0, failures_ = 0;
};

}  // namespace gnep::lcmd
