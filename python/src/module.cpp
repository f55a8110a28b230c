// gnep._gnep: the extension module; python/gnep/__init__.py is the package's face.
#include "convert.hpp"

#include <gnep/version.hpp>

NB_MODULE(_gnep, m) {
  m.doc() = "gnep: generalized Nash equilibria of intersection trajectory games (C++ core)";
  m.attr("__version__") = gnep::kVersion;  // project()'s version
  gnep_py::bind_model(m);
  gnep_py::bind_solver(m);
  gnep_py::bind_planner(m);
  gnep_py::bind_sim(m);
}
