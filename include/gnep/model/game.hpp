// The intersection game: an immutable description (intersection, agents, grids, weights) and the
// per-cycle sampled trajectories of every strategy, stored in memory sized once at creation.
#pragma once

#include "gnep/common.hpp"
#include "gnep/geometry/ellipse.hpp"
#include "gnep/geometry/intersection.hpp"
#include "gnep/model/cost.hpp"
#include "gnep/model/strategy.hpp"
#include "gnep/model/vehicle.hpp"

#include <string>
#include <vector>

namespace gnep {

// State of an agent on its route: arc length s along its reference path [m], lateral offset d
// [m] (> 0 left), speed v [m/s] and longitudinal acceleration a [m/s^2].
struct AgentState {
  double s = 0.0, d = 0.0, v = 0.0, a = 0.0;
};

struct AgentSpec {
  std::string name = "agent";
  Route route;
  Vehicle vehicle;
  SafetyZone zone;       // how this agent sizes every car's safety zone (its own caution)
  CostWeights weights;
  GridSpec grid;
  AgentState initial;
  double completion_margin = 5.0;  // the manoeuvre is complete this far past the turn's end [m]
  // Arc lengths of the path knots [m]; all 0: turn begin - 4 m, path centre, turn end + 4 m.
  std::array<double, kPathKnots> knot_s{{0.0, 0.0, 0.0}};
  double knot_relax = 10.0;  // distance after the last knot over which the offset returns to 0 [m]
};

struct HorizonSpec {
  double dt = 0.1;        // [s]
  double duration = 8.0;  // [s]; samples at t = 0, dt, ..., duration
};

struct ScenarioSpec {
  std::string name = "scenario";
  IntersectionSpec intersection;
  HorizonSpec horizon;
  std::vector<AgentSpec> agents;
};

// What the game's memory is sized for (set once; set_states never exceeds it).
struct GameCapacity {
  int max_strategies = 256;  // per agent
  int max_steps = 201;       // samples per trajectory
};

// A read-only view of one sampled trajectory (strategy k of agent i).
struct TrajectoryView {
  const double *t, *x, *y, *yaw, *v, *a, *j_lon, *kappa, *a_lat, *j_lat, *progress, *offset;
  int steps;
};

struct ProfileReport {
  bool feasible = false;
  int num_agents = 0;
  std::array<double, kMaxAgents> cost{};        // Q_i
  std::array<double, kMaxAgents> unary_cost{};  // U_i
  std::array<double, kMaxAgents> interaction_cost{};  // sum_j P_i
  std::array<UnaryTerms, kMaxAgents> unary{};
  std::array<UnaryConstraints, kMaxAgents> constraints{};
  double worst_collision = -1e9;  // max over pairs of -min footprint separation [m]; <= 0 ok
  double min_scale = 1e9;         // smallest contact scale over pairs (agent 0's perspective)
};

class IntersectionGame;

// A profile of one game mapped onto another game's grids (same agents): each agent's strategy
// becomes the nearest one of the new grid. For warm starts when the grid changes.
Profile map_profile(const IntersectionGame& from, const Profile& profile, const IntersectionGame& to) noexcept;

class IntersectionGame {
 public:
  IntersectionGame() = default;
  static Expected<IntersectionGame> create(const ScenarioSpec& spec, const GameCapacity& capacity = {});

  // Re-samples every strategy from new agent states (one planning cycle). Never allocates.
  // Returns kNonFinite, kOffRoad or kOutOfRange and leaves the game as it was on bad input.
  Errc set_states(const AgentState* states, int count) noexcept;

  int num_agents() const noexcept { return static_cast<int>(agents_.size()); }
  int num_strategies(int i) const noexcept { return grids_[i].size(); }
  int num_steps() const noexcept { return steps_; }
  double dt() const noexcept { return spec_.horizon.dt; }
  const ScenarioSpec& spec() const noexcept { return spec_; }
  const AgentSpec& agent(int i) const noexcept { return agents_[i]; }
  const StrategyGrid& grid(int i) const noexcept { return grids_[i]; }
  // The grid's axes, for a swarm's coordinates (the solvers' game interface).
  int num_axes(int i) const noexcept { return grids_[i].num_axes; }
  int axis_size(int i, int d) const noexcept { return grids_[i].axis_size[d]; }
  int axis_stride(int i, int d) const noexcept { return grids_[i].axis_stride[d]; }
  const Intersection& intersection() const noexcept { return intersection_; }
  const ReferencePath& path(int i) const noexcept { return paths_[i]; }
  const AgentState& state(int i) const noexcept { return states_[i]; }

  // Unary part U_i(k) and feasibility of strategy k alone (dynamic limits, road boundary).
  double unary_cost(int i, int k) const noexcept { return banks_[i].unary_cost[k]; }
  bool unary_feasible(int i, int k) const noexcept { return banks_[i].feasible[k] != 0; }
  // Every interaction cost is >= 0 (weights are validated >= 0, every term is): the solvers may
  // prune best responses by unary cost.
  static constexpr bool interaction_costs_nonnegative() noexcept { return true; }
  const UnaryTerms& unary_terms(int i, int k) const noexcept { return banks_[i].terms[k]; }
  const UnaryConstraints& unary_constraints(int i, int k) const noexcept { return banks_[i].constraints[k]; }

  // Hot path: weighted interaction costs P_i(ki, kj) and P_j(kj, ki); false if the footprints
  // collide (the pair is infeasible; costs then undefined). No allocation, thread-safe.
  bool pair_costs(int i, int j, int ki, int kj, double* cost_i, double* cost_j) const noexcept;
  // The same, counting what the broad phase let through (for the bench; not for the hot path).
  struct BroadPhaseCounts {
    long long steps = 0, window_steps = 0, box_tests = 0, ellipse_steps = 0;
  };
  bool pair_costs_counted(int i, int j, int ki, int kj, double* cost_i, double* cost_j,
                          BroadPhaseCounts* counts) const noexcept;
  // The same pair with its raw terms (no culling of the minimum separation search).
  PairTerms pair_terms(int i, int j, int ki, int kj) const noexcept;

  // Q_i, terms and constraints of a whole profile.
  ProfileReport evaluate(const Profile& profile) const noexcept;

  TrajectoryView trajectory(int i, int k) const noexcept;
  Ellipse safety_ellipse(int perspective, int i, int k, int step) const noexcept;
  OrientedBox footprint(int i, int k, int step) const noexcept;

  // Bytes of trajectory storage held (for the bench's workspace figures).
  std::size_t memory_bytes() const noexcept;

 private:
  struct Bank;          // per-agent sampled trajectories (SoA)
  struct PathTable;     // one distinct lateral-offset path, resampled by driven arc length
  struct Bank {
    int strategies = 0;
    std::vector<double> x, y, yaw, c, s, v, a, j_lon, kappa, a_lat, j_lat, progress, offset;  // [k * T + t]
    // Safety ellipses per perspective group g: [(g * K + k) * T + t].
    std::vector<EllipseShape> shape;
    std::vector<double> radius;
    // Window bounding boxes for the broad phase: [(k * W + w) * 4].
    std::vector<double> window_box;
    std::vector<double> unary_cost;
    std::vector<UnaryTerms> terms;
    std::vector<UnaryConstraints> constraints;
    std::vector<unsigned char> feasible;
  };
  struct SpeedTable {  // one distinct speed profile sampled at every step: v, a, jerk, progress
    std::vector<double> v, a, j, progress;
  };
  struct PathTable {
    // Per reference-arc-length sample: driven arc length, pose, cos/sin of yaw, curvature and its
    // derivative, lateral offset, and the footprint's road margin (min over its corners) [m].
    std::vector<double> sigma, x, y, yaw, c, s, kappa, dkappa, d, road;
    int n = 0;     // capacity
    int used = 0;  // points filled this cycle (as far as any strategy can drive)
  };

  template <bool kCount>
  bool pair_costs_impl(int i, int j, int ki, int kj, double* cost_i, double* cost_j,
                       BroadPhaseCounts* counts) const noexcept;
  Errc validate_state(int i, const AgentState& st) const noexcept;
  void sample_agent(int i) noexcept;
  void build_path_table(int i, int p) noexcept;
  void build_speed_table(int i, int q) noexcept;

  ScenarioSpec spec_;
  std::vector<AgentSpec> agents_;
  Intersection intersection_;
  std::vector<ReferencePath> paths_;
  std::vector<StrategyGrid> grids_;
  std::vector<AgentState> states_;
  std::vector<Bank> banks_;
  std::vector<std::vector<PathTable>> path_tables_;
  std::vector<std::vector<SpeedTable>> speed_tables_;
  std::vector<int> group_;          // perspective group of each agent (identical zones share one)
  std::vector<SafetyZone> group_zone_;
  std::vector<double> t_;           // sample times [s]
  int steps_ = 0, windows_ = 0, capacity_steps_ = 0;
  static constexpr int kWindow = 8;  // time steps per broad-phase window
  double table_step_ = 0.1;          // reference arc-length step of path tables [m]
  int table_points_ = 0;
};

}  // namespace gnep
