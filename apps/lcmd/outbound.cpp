#include "outbound.hpp"

#include "snapshot.hpp"

#include <algorithm>
#include <cstring>

namespace gnep::lcmd {

Publisher::Publisher(PublishSink& sink, std::string trajectory_channel, std::string prediction_channel,
                     std::string status_channel)
    : sink_(sink),
      trajectory_channel_(std::move(trajectory_channel)),
      prediction_channel_(std::move(prediction_channel)),
      status_channel_(std::move(status_channel)) {
  // Size the messages and buffers for the largest plan and the longest status text.
  trajectory_.points.resize(kMaxPlanPoints);
  trajectory_.num_points = kMaxPlanPoints;
  trajectory_buffer_.resize(static_cast<std::size_t>(trajectory_.getEncodedSize()));
  status_.message.assign(kMaxMessageChars, 'x');
  status_buffer_.resize(static_cast<std::size_t>(status_.getEncodedSize()));
  status_.message.clear();
}

bool Publisher::send_trajectory(const char* channel, std::int64_t& seq, const PlanTrajectory& plan) noexcept {
  gnep_lcm::trajectory_t& m = trajectory_;
  m.utime = wall_utime();
  m.seq = seq++;
  m.source_utime = plan.source_utime;
  m.source_seq = plan.source_seq;
  m.object_id = plan.object_id;
  m.type = plan.type;
  const int n = std::clamp(plan.num_points, 0, kMaxPlanPoints);
  m.num_points = n;
  m.points.resize(static_cast<std::size_t>(n));  // within the capacity reserved above
  for (int i = 0; i < n; ++i) {
    const PlanPoint& p = plan.points[static_cast<std::size_t>(i)];
    gnep_lcm::trajectory_point_t& q = m.points[static_cast<std::size_t>(i)];
    q.t = p.t; q.x = p.x; q.y = p.y; q.yaw = p.yaw; q.v = p.v; q.a = p.a; q.kappa = p.kappa; q.s = p.s;
  }
  const int size = m.encode(trajectory_buffer_.data(), 0, static_cast<int>(trajectory_buffer_.size()));
  const bool ok = size > 0 && sink_.publish(channel, trajectory_buffer_.data(), size) == 0;
  ok ? ++published_ : ++failures_;
  return ok;
}

bool Publisher::publish_trajectory(const PlanTrajectory& plan) noexcept {
  return send_trajectory(trajectory_channel_.c_str(), trajectory_seq_, plan);
}

bool Publisher::publish_prediction(const PlanTrajectory& plan) noexcept {
  return send_trajectory(prediction_channel_.c_str(), prediction_seq_, plan);
}

bool Publisher::publish_status(const StatusFields& s) noexcept {
  gnep_lcm::planner_status_t& m = status_;
  m.utime = wall_utime();
  m.source_seq = s.source_seq;
  m.source_utime = s.source_utime;
  m.code = s.code;
  const char* text = s.message != nullptr ? s.message : "";
  m.message.assign(text, std::min<std::size_t>(std::strlen(text), kMaxMessageChars));  // fits the capacity
  m.trajectory_type = s.trajectory_type;
  m.solve_ms = s.solve_ms;
  m.cycle_ms = s.cycle_ms;
  m.j_exact = s.j_exact;
  m.evaluations = s.evaluations;
  m.opponent_id = s.opponent_id;
  m.num_objects = s.num_objects;
  m.num_conflicting = s.num_conflicting;
  const int size = m.encode(status_buffer_.data(), 0, static_cast<int>(status_buffer_.size()));
  const bool ok = size > 0 && sink_.publish(status_channel_.c_str(), status_buffer_.data(), size) == 0;
  ok ? ++published_ : ++failures_;
  return ok;
}

}  // namespace gnep::lcmd
