// The memory of a GameData (sized once by GameModel::create_data): per agent, each distinct path
// and speed half sampled, and every strategy's trajectory, safety zones and broad-phase boxes.
// Internal: read through GameData and TrajectoryView.
#pragma once

#include "gnep/geometry/ellipse.hpp"
#include "gnep/model/cost.hpp"
#include "gnep/model/constraints.hpp"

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

// One distinct speed profile sampled at every step: speed, acceleration, jerk, driven distance.
struct SpeedTable {
  std::vector<double> v, a, j, progress;
};

// Every strategy of one agent, sampled (structure of arrays, index [k * T + t]).
struct TrajectoryBank {
  int strategies = 0;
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
