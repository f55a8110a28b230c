// Out-of-line definitions of the gnep_lcm message constants. lcm-gen 1.3.1 declares them as
// in-class `static const` members only (not inline in C++17), so any use that binds them to a
// reference (std::min, test assertions) needs one definition somewhere: here.
#include <gnep_lcm/object_t.hpp>
#include <gnep_lcm/planner_status_t.hpp>
#include <gnep_lcm/trajectory_t.hpp>

namespace gnep_lcm {

const int16_t object_t::CLASS_UNKNOWN, object_t::CLASS_CAR, object_t::CLASS_TRUCK, object_t::CLASS_BUS,
    object_t::CLASS_MOTORCYCLE, object_t::CLASS_BICYCLE, object_t::CLASS_PEDESTRIAN;

const int8_t trajectory_t::TYPE_NORMAL, trajectory_t::TYPE_FALLBACK, trajectory_t::TYPE_ESTOP;

const int16_t planner_status_t::OK, planner_status_t::OK_APPROXIMATE, planner_status_t::OK_EGO_ALONE, planner_status_t::OK_STOP_SIGN, planner_status_t::OK_GIVE_WAY, planner_status_t::OK_YIELD,
    planner_status_t::DEADLINE_MISSED, planner_status_t::ERR_TOO_LARGE, planner_status_t::ERR_TRUNCATED,
    planner_status_t::ERR_FINGERPRINT, planner_status_t::ERR_COUNT_OVER_CAP, planner_status_t::ERR_DECODE,
    planner_status_t::ERR_NON_FINITE, planner_status_t::ERR_INVALID_FIELD, planner_status_t::ERR_EGO_MISSING,
    planner_status_t::ERR_EGO_OFF_MAP, planner_status_t::ERR_STALE, planner_status_t::ERR_FUTURE,
    planner_status_t::ERR_REPEATED_SEQ, planner_status_t::ERR_OUT_OF_ORDER, planner_status_t::ERR_TOO_MANY_OBJECTS,
    planner_status_t::ERR_WATCHDOG, planner_status_t::ERR_OVERLOAD, planner_status_t::ERR_PLANNER,
    planner_status_t::ERR_SECOND_PUBLISHER;

}  // namespace gnep_lcm
