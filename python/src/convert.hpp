// What every binding file shares: numpy arrays from C++ vectors, JSON <-> Python objects, errors.
#pragma once

#include <gnep/common.hpp>

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/string.h>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace gnep_py {

namespace nb = nanobind;

// A numpy array that owns `values` (shape rows x cols, or 1-D when cols == 0).
template <class T>
nb::object to_numpy(std::vector<T> values, std::size_t rows, std::size_t cols = 0) {
  auto* owned = new std::vector<T>(std::move(values));
  nb::capsule owner(owned, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  if (cols == 0) return nb::cast(nb::ndarray<nb::numpy, T>(owned->data(), {rows}, owner));
  return nb::cast(nb::ndarray<nb::numpy, T>(owned->data(), {rows, cols}, owner));
}
template <class T>
nb::object to_numpy(std::vector<T> values) {
  const std::size_t n = values.size();
  return to_numpy(std::move(values), n);
}

// Python object (dict, list, numbers, str, None) <-> JSON, through the json module.
nlohmann::json to_json(nb::handle obj);
nb::object from_json(const nlohmann::json& j);

// Raises ValueError with the library's message.
[[noreturn]] void raise_value_error(const std::string& message);
inline void check(const gnep::Error& e, const std::string& where = "") {
  if (e.code != gnep::Errc::kOk) raise_value_error(where + e.message);
}

void bind_model(nb::module_& m);
void bind_solver(nb::module_& m);
void bind_planner(nb::module_& m);
void bind_sim(nb::module_& m);

}  // namespace gnep_py
