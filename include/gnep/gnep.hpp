// gnep: Generalized Nash equilibria of intersection trajectory games, in real time.
// The one header to include.
#pragma once

#include "gnep/common.hpp"
#include "gnep/geometry/ellipse.hpp"
#include "gnep/geometry/intersection.hpp"
#include "gnep/geometry/reference_path.hpp"
#include "gnep/model/constraints.hpp"
#include "gnep/model/cost.hpp"
#include "gnep/model/game.hpp"
#include "gnep/model/scenarios.hpp"
#include "gnep/model/spec.hpp"
#include "gnep/model/strategy.hpp"
#include "gnep/model/table_game.hpp"
#include "gnep/model/trajectory.hpp"
#include "gnep/model/vehicle.hpp"
#include "gnep/planner/drivability.hpp"
#include "gnep/planner/planner.hpp"
#include "gnep/planner/world.hpp"
#include "gnep/solver/solver.hpp"
#if !GNEP_EMBEDDED  // FCL, the reference: not in the embedded profile
#include "gnep/verify/fcl_check.hpp"
#endif
#include "gnep/version.hpp"
