// The memory of a GameData (sized once by GameModel::create_data): per agent, each distinct path
// and speed half sampled, and every strategy's trajectory, safety zones and broad-phase boxes.
// Internal: read through GameData and TrajectoryView.
#pragma once

#include "gnep/geometry/ellipse.hpp"
#include "gnep/model/cost.hpp"
#include "gnep/model/constraints.hpp"
#include "gnep/model/vehicle.hpp"

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

namespace gnep::detail {

// One distinct lateral-offset path, resampled every `step` of reference arc length: driven arc
// length, pose, cos/sin of yaw, curvature and its derivative, lateral offset, and the
// footprint's road margin (min over its corners) [m].
struct PathTable {
  std::vector<double> sigma, x, y, yaw, c, s, kappa, dkappa, d, road;
  int n = 0;     // capacity
  int used = 0;  // points filled this cycle (as far as any strategy can drive)
};

// The reference path at the points of an agent's path tables (arc length state.s + n step, the
// same for every path of the agent): pose, curvature and its slope, sin/cos of the heading.
// Filled this cycle as far as a path table has read it (`filled`): each point is computed once
// per agent rather than once per path.
struct ReferenceSamples {
  std::vector<double> x, y, yaw, kappa, dkappa, sin_yaw, cos_yaw;
  int filled = 0;
};

// One distinct speed profile sampled at every step: speed, acceleration, jerk, driven distance.
struct SpeedTable {
  std::vector<double> v, a, j, progress;
};

// Which rows of a bank hold this cycle's samples: row k is sampled when tag[k] == done (each
// set_states starts a new cycle: done += 2; busy == done + 1 while one thread samples the row).
// Sized once; copies copy the tags.
struct RowTags {
  std::unique_ptr<std::atomic<std::uint32_t>[]> tag;
  int n = 0;
  std::uint32_t done = 1;
  RowTags() = default;
  explicit RowTags(int rows) : tag(new std::atomic<std::uint32_t>[static_cast<std::size_t>(rows)]), n(rows) {
    for (int k = 0; k < n; ++k) tag[k].store(0, std::memory_order_relaxed);
  }
  RowTags(const RowTags& o) : RowTags(o.n) {
    done = o.done;
    for (int k = 0; k < n; ++k) tag[k].store(o.tag[k].load(std::memory_order_relaxed), std::memory_order_relaxed);
  }
  RowTags& operator=(const RowTags& o) {
    if (this != &o) *this = RowTags(o);
    return *this;
  }
  RowTags(RowTags&&) noexcept = default;
  RowTags& operator=(RowTags&&) noexcept = default;
  // A new cycle: every row unsampled (tags reset only when the counter would wrap).
  void next_cycle() noexcept {
    if (done >= 0xFFFFFFF0u) {
      for (int k = 0; k < n; ++k) tag[k].store(0, std::memory_order_relaxed);
      done = 1;
    } else {
      done += 2;
    }
  }
};

// Every strategy of one agent (structure of arrays, index [k * T + t]). set_states computes each
// strategy's unary cost, terms, constraints and feasibility; its samples (trajectory, safety
// ellipses, window boxes) are written on first read (GameData::sample_row), from the same tables
// by the same code, so every value is the one a full sampling gives.
struct TrajectoryBank {
  int strategies = 0;
  // What a row's sampling reads besides the tables: the car and each strategy's path and speed.
  Vehicle car;
  std::vector<int> path_index, speed_index;
  RowTags sampled;
  std::vector<double> x, y, yaw, c, s, v, a, j_lon, kappa, a_lat, j_lat, progress, offset;
  // Safety ellipses per perspective group g: [(g * K + k) * T + t].
  std::vector<EllipseShape> shape;
  std::vector<double> radius;
  // Window bounding boxes for the broad phase: [(k * W + w) * 4] = x0, x1, y0, y1.
  std::vector<double> window_box;
  std::vector<double> unary_cost;
  std::vector<UnaryTerms> terms;
  std::vector<UnaryConstraints> constraints;
  std::vector<unsigned char> feasible;
};

}  // namespace gnep::detail
