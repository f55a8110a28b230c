// The intersection game's model: everything that never changes between planning cycles (the
// intersection, every agent's route, vehicle, zone, weights and strategy grid, the horizon),
// validated and built once. Immutable after create(): one model serves any number of GameData
// workspaces (threads, Monte Carlo runs, opponent hypotheses) without copies.
#pragma once

#include "gnep/common.hpp"
#include "gnep/geometry/intersection.hpp"
#include "gnep/model/spec.hpp"

#include <vector>

namespace gnep {

class GameData;

class GameModel {
 public:
  using Data = GameData;

  GameModel() = default;
  // Validates the spec (errors name the field) and builds the routes, grids and road raster.
  // The agents' initial states are validated too (they are create_data()'s first states).
  static Expected<GameModel> create(const ScenarioSpec& spec, const GameCapacity& capacity = {});

  // A workspace sized for this model, sampled at the spec's initial states. Allocates.
  GameData create_data() const;

  int num_agents() const noexcept { return static_cast<int>(agents_.size()); }
  int num_strategies(int i) const noexcept { return grids_[i].size(); }
  int num_steps() const noexcept { return steps_; }
  double dt() const noexcept { return spec_.horizon.dt; }
  const ScenarioSpec& spec() const noexcept { return spec_; }
  // The agent as built: knot_s resolved when the spec left them 0.
  const AgentSpec& agent(int i) const noexcept { return agents_[i]; }
  const StrategyGrid& grid(int i) const noexcept { return grids_[i]; }
  // The grid's axes, for a swarm's coordinates (the solvers' model interface).
  int num_axes(int i) const noexcept { return grids_[i].num_axes; }
  int axis_size(int i, int d) const noexcept { return grids_[i].axis_size[d]; }
  int axis_stride(int i, int d) const noexcept { return grids_[i].axis_stride[d]; }
  const Intersection& intersection() const noexcept { return intersection_; }
  const ReferencePath& path(int i) const noexcept { return paths_[i]; }
  // Every interaction cost is >= 0 (weights are validated >= 0, every term is): the solvers may
  // prune best responses by unary cost.
  static constexpr bool interaction_costs_nonnegative() noexcept { return true; }

  // kOk, or why state st cannot be agent i's: kNonFinite, kOutOfRange (v in [0, 70] m/s,
  // |a| <= 20 m/s^2, |d| <= 5 m, s within 50 m of the route) or kOffRoad.
  Errc check_state(int i, const AgentState& st) const noexcept;

  // Perspective groups: agents whose safety zones are identical share one set of ellipses.
  int num_groups() const noexcept { return static_cast<int>(group_zone_.size()); }
  int group(int i) const noexcept { return group_[i]; }
  const SafetyZone& group_zone(int g) const noexcept { return group_zone_[g]; }
  // Broad phase: time steps per window, windows per trajectory.
  static constexpr int kWindow = 8;
  int num_windows() const noexcept { return windows_; }
  // Path tables: reference arc-length step [m] and points of capacity.
  double table_step() const noexcept { return table_step_; }
  int table_points() const noexcept { return table_points_; }
  const double* times() const noexcept { return t_.data(); }  // sample times [s], num_steps()

 private:
  ScenarioSpec spec_;
  std::vector<AgentSpec> agents_;
  Intersection intersection_;
  std::vector<ReferencePath> paths_;
  std::vector<StrategyGrid> grids_;
  std::vector<int> group_;
  std::vector<SafetyZone> group_zone_;
  std::vector<double> t_;
  int steps_ = 0, windows_ = 0;
  double table_step_ = 0.1;
  int table_points_ = 0;

  Error add_agent(int i, const GameCapacity& cap);
  Error check_initial_states() const;
};

}  // namespace gnep
