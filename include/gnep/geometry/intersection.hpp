// A 4-way unsignalized intersection: one lane per direction, right-hand traffic, arms with any
// headings. Builds the reference path of every manoeuvre and answers drivable-area queries.
#pragma once

#include "gnep/common.hpp"
#include "gnep/geometry/reference_path.hpp"

#include <array>
#include <vector>

namespace gnep {

struct ArmSpec {
  double heading = 0.0;     // direction from the centre out along the arm [rad]
  double length = 60.0;     // from the centre to the arm's end [m]
  double turn_start = 0.0;  // distance from the centre where turns begin [m]; 0: 2 lane widths
  // A stop sign: every car arriving on this arm comes to a full stop at the stop line before it
  // enters the junction (an all-way stop: every arm's). Off: the paper's uncontrolled junction.
  bool stop = false;
  // A give-way sign: cars arriving on this arm give way to the cars on the arms without one (the
  // priority road), waiting at the stop line (Intersection::right_of_way). Off on every arm: no
  // priority road.
  bool give_way = false;
  // Distance of the arm's stop line from the centre [m]; on the straight approach (>= turn_start,
  // < length) where a stop or give-way sign uses it. 10.5: where the SUMO network of tools/sumo
  // begins the junction (its stop line).
  double stop_line = 10.5;
};

struct IntersectionSpec {
  double lane_width = 3.15;  // [m]; the road of each arm is two lanes wide
  // Arms in counter-clockwise order. Default: the paper's track, arms to NE, NW, SW, SE.
  std::array<ArmSpec, 4> arms{{{0.7853981633974483}, {2.356194490192345}, {3.9269908169872414}, {5.497787143782138}}};
  double path_ds = 0.05;  // spacing of the reference paths' arc-length tables [m]
  // Left and right turns: the bound on |dkappa/ds| their clothoids keep where the turn is long
  // enough [1/m^2]. 0.025: the geometric lateral jerk v^3 dkappa/ds stays within the Zoe's 2.5 m/s^3
  // up to 4.6 m/s, its steering rate below 0.25 rad/s at 4 m/s.
  double turn_curvature_rate = 0.025;
  // How far beyond the intersection's centre a left turn's midpoint passes [m] (> 0: away from
  // the corner of its lane centre lines): the opposite left turns cross each other as on the
  // paper's track. 0.15: radius 4.3 m on the default map, the widest with which gnep-sim still
  // reproduces both paper cases' timings (0.5: 4.9 m, Ego turns faster than the paper's car).
  double left_turn_past_centre = 0.15;
  // Right before left: between two arms of equal rank (both with or both without a give-way
  // sign), a car gives way to one arriving from its right (Intersection::right_of_way).
  bool right_before_left = false;
};

enum class Manoeuvre : std::uint8_t { kLeft = 0, kStraight = 1, kRight = 2 };
const char* to_string(Manoeuvre m) noexcept;

struct Route {
  int from_arm = 0;  // arm the vehicle arrives on (index into IntersectionSpec::arms)
  Manoeuvre manoeuvre = Manoeuvre::kLeft;
};

// Which of two cars on conflicting routes has the right of way by the junction's rules.
enum class RightOfWay : std::uint8_t {
  kNone = 0,    // no rule decides (the uncontrolled junction; the same rank, nobody from the right)
  kFirst = 1,   // the car on the first route has it: the other gives way
  kSecond = 2,  // the car on the second route has it
};
const char* to_string(RightOfWay r) noexcept;

// Where two reference paths come closer than the sum of their half corridor widths.
struct ConflictZone {
  bool exists = false;
  double a_enter = 0.0, a_exit = 0.0;  // arc-length interval on path A [m]
  double b_enter = 0.0, b_exit = 0.0;  // arc-length interval on path B [m]
  double min_distance = 0.0;           // closest approach of the two centre lines [m]
  Vec2 point{0.0, 0.0};                // midpoint of the closest approach
};

class Intersection {
 public:
  Intersection() = default;
  static Expected<Intersection> create(const IntersectionSpec& spec);

  const IntersectionSpec& spec() const noexcept { return spec_; }
  double lane_width() const noexcept { return spec_.lane_width; }

  // Arm a route leaves on, and its reference path (approach, turn, exit), with the path's
  // landmarks (turn begin/end, centre) set. A left or right turn is clothoid-arc-clothoid,
  // symmetric about the lane centre lines' intersection I, each clothoid long enough for
  // |dkappa/ds| <= turn_curvature_rate where the sweep allows: curvature continuous, its rate
  // bounded and piecewise constant. Its radius from the lane geometry: a right turn's arc is the
  // circular arc tangent to both centre lines from where both arms' turns may start (turn_start;
  // concentric with the curb fillet, 4.7 m on the default map); a left turn's midpoint lies
  // left_turn_past_centre beyond the intersection's centre, as seen from I (4.3 m on the default
  // map). Straight on: a septic Hermite curve (curvature and its slope continuous, zero at both
  // joins).
  int exit_arm(const Route& route) const noexcept;
  Expected<ReferencePath> reference_path(const Route& route) const;

  // Signed distance to the road boundary [m]: > 0 on the road. O(1): a raster near the centre,
  // exact strip distances on the arms. Within 5 cm of the exact distance.
  double road_margin(const Vec2& p) const noexcept;
  bool on_road(const Vec2& p) const noexcept { return road_margin(p) >= 0.0; }
  // Exact signed distance to the boundary polygon (slow: for tests and setup checks).
  double road_margin_exact(const Vec2& p) const noexcept;

  ConflictZone conflict_zone(const ReferencePath& a, double half_width_a, const ReferencePath& b,
                             double half_width_b) const;

  // The junction's rules (ArmSpec::give_way, IntersectionSpec::right_before_left; none: the
  // paper's uncontrolled junction, where every answer is kNone). Between routes a and b from
  // different arms, in this order: (1) an arm without a give-way sign ranks above one with;
  // (2) at equal rank, right before left: the car arriving from the other's right (the arm a right
  // turn leaves by); (3) at equal rank from opposite arms, a left turn gives way to the oncoming
  // car going straight or right. Whether the two routes conflict at all is the caller's question.
  bool has_rules() const noexcept;
  RightOfWay right_of_way(const Route& a, const Route& b) const noexcept;

  // Boundary polygon (counter-clockwise) of the drivable area, for drawing and tests.
  const std::vector<Vec2>& boundary() const noexcept { return boundary_; }
  double turn_start(int arm) const noexcept { return turn_start_[arm]; }

 private:
  double strip_margin(const Vec2& p) const noexcept;

  IntersectionSpec spec_;
  std::array<double, 4> turn_start_{};
  std::array<Vec2, 4> arm_dir_{}, arm_normal_{};  // unit vectors out along each arm and to its left
  std::vector<Vec2> boundary_;
  // Raster of road_margin_exact over the square [-half, half]^2 at resolution cell_.
  std::vector<float> raster_;
  int raster_n_ = 0;
  double raster_half_ = 0.0, cell_ = 0.1;
};

}  // namespace gnep
