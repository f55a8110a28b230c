// One (model, data) pair as the solvers' internal game: sizes from the model, costs from the
// model's free functions on (model, data), found by argument-dependent lookup.
#pragma once

#include "gnep/common.hpp"

#include <type_traits>
#include <utility>

namespace gnep::detail {

// Whether Model declares its interaction costs >= 0 (then, and only then, pruning is allowed).
template <class G, class = void>
struct declares_nonnegative : std::false_type {};
template <class G>
struct declares_nonnegative<G, std::void_t<decltype(std::declval<const G&>().interaction_costs_nonnegative())>>
    : std::true_type {};
template <class G>
bool prunable(const G& model) noexcept {
  if constexpr (declares_nonnegative<G>::value) return model.interaction_costs_nonnegative();
  else return false;
}

// Whether data was made for model's sizes: data.fits(model) where the data type declares it
// (GameData does), else true (the model's sizes are all a solve reads).
template <class D, class M, class = void>
struct declares_fits : std::false_type {};
template <class D, class M>
struct declares_fits<D, M, std::void_t<decltype(std::declval<const D&>().fits(std::declval<const M&>()))>>
    : std::true_type {};
template <class M, class D>
bool data_fits(const M& model, const D& data) noexcept {
  if constexpr (declares_fits<D, M>::value) return data.fits(model);
  else return true;
}

// The model's free functions, called from outside BoundGame's scope (its members share their names).
template <class M, class D>
double call_unary_cost(const M& m, const D& d, int i, int k) noexcept { return unary_cost(m, d, i, k); }
template <class M, class D>
bool call_unary_feasible(const M& m, const D& d, int i, int k) noexcept { return unary_feasible(m, d, i, k); }
template <class M, class D>
bool call_pair_costs(const M& m, const D& d, int i, int j, int ki, int kj, double* ci, double* cj) noexcept {
  return pair_costs(m, d, i, j, ki, kj, ci, cj);
}

template <class Model>
struct BoundGame {
  using Data = typename Model::Data;
  const Model* model = nullptr;
  const Data* data = nullptr;  // null while sizing (setup reads sizes only)

  int num_agents() const noexcept { return model->num_agents(); }
  int num_strategies(int i) const noexcept { return model->num_strategies(i); }
  int num_axes(int i) const noexcept { return model->num_axes(i); }
  int axis_size(int i, int d) const noexcept { return model->axis_size(i, d); }
  int axis_stride(int i, int d) const noexcept { return model->axis_stride(i, d); }
  bool interaction_costs_nonnegative() const noexcept { return prunable(*model); }
  double unary_cost(int i, int k) const noexcept { return call_unary_cost(*model, *data, i, k); }
  bool unary_feasible(int i, int k) const noexcept { return call_unary_feasible(*model, *data, i, k); }
  bool pair_costs(int i, int j, int ki, int kj, double* ci, double* cj) const noexcept {
    return call_pair_costs(*model, *data, i, j, ki, kj, ci, cj);
  }
};

}  // namespace gnep::detail
