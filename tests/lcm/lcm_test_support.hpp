// Helpers of the LCM tests: valid object lists of the paper's scenarios, encoding, and the bad
// inputs the daemon must survive (each with the status code it must get).
#pragma once

#include "inbound.hpp"
#include "snapshot.hpp"

#include <gnep/model/scenarios.hpp>
#include <gnep_lcm/object_list_t.hpp>
#include <gnep_lcm/planner_status_t.hpp>

#include <cstdint>
#include <limits>
#include <map>
#include <utility>
#include <string>
#include <vector>

namespace gnep::lcmd::test {

inline gnep_lcm::object_t make_car(std::int64_t id, double x, double y, double yaw, double v) {
  gnep_lcm::object_t o{};
  o.id = id;
  o.classification = gnep_lcm::object_t::CLASS_CAR;
  o.x = x; o.y = y; o.yaw = yaw; o.v = v; o.a = 0.0;
  o.length = 4.09; o.width = 1.73;
  o.existence_probability = 1.0;
  o.position_covariance[0] = o.position_covariance[3] = 0.01;
  o.yaw_variance = 1e-4;
  o.v_variance = 0.01;
  return o;
}

// utime argument meaning "the wall clock when the message is complete" (building the first list
// builds the map, which takes long under sanitizers: a utime taken before would be stale).
inline constexpr std::int64_t kNow = -1;

// A car on `route` at arc length s [m] and speed v [m/s] (paths cached per route).
inline gnep_lcm::object_t car_on_route(const Intersection& map, const Route& route, std::int64_t id, double s,
                                       double v) {
  static std::map<std::pair<const Intersection*, int>, ReferencePath> cache;
  const auto key = std::make_pair(&map, route.from_arm * 3 + static_cast<int>(route.manoeuvre));
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, map.reference_path(route).value()).first;
  const ReferencePath& path = it->second;
  const PathPoint p = path.at(s);
  return make_car(id, p.x, p.y, wrap_angle(p.yaw), v);
}

// Paper case 1 (ego from arm 0, opponent from arm 2, both turning left) at the given states.
inline gnep_lcm::object_list_t paper_list(std::int64_t seq, std::int64_t utime, double ego_s = 28.0,
                                          double ego_v = 7.0, double opp_s = 33.0, double opp_v = 7.5,
                                          bool with_opponent = true) {
  static const Intersection map = Intersection::create(IntersectionSpec{}).value();
  gnep_lcm::object_list_t m;
  m.utime = utime;
  m.seq = seq;
  m.frame_id = "map";
  m.has_ego = 1;
  m.ego = car_on_route(map, Route{kArmNorthEast, Manoeuvre::kLeft}, 1, ego_s, ego_v);
  if (with_opponent) m.objects.push_back(car_on_route(map, Route{kArmSouthWest, Manoeuvre::kLeft}, 2, opp_s, opp_v));
  m.num_objects = static_cast<std::int32_t>(m.objects.size());
  if (utime == kNow) m.utime = wall_utime();
  return m;
}

template <class Msg>
std::vector<std::uint8_t> encode(const Msg& m) {
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(buf.data(), 0, static_cast<int>(buf.size()));
  return buf;
}

struct BadInput {
  std::string name;
  std::vector<std::uint8_t> bytes;
  std::int16_t code;      // the planner_status_t code it must get
  bool needs_gate_state;  // the code depends on an earlier accepted list (seq checks)
};

// Every kind of bad input, built around a valid list with sequence number `seq` sent at `utime`.
// The repeated / out-of-order ones assume that list `last_seq` was accepted just before.
inline std::vector<BadInput> bad_inputs(std::int64_t seq, std::int64_t utime, std::int64_t last_seq) {
  using S = gnep_lcm::planner_status_t;
  std::vector<BadInput> out;
  const auto valid = paper_list(seq, utime);
  if (utime == kNow) utime = valid.utime;
  const std::vector<std::uint8_t> good = encode(valid);

  out.push_back({"truncated (half the bytes)", {good.begin(), good.begin() + static_cast<long>(good.size() / 2)},
                 S::ERR_TRUNCATED, false});
  out.push_back({"truncated (4 bytes)", {good.begin(), good.begin() + 4}, S::ERR_TRUNCATED, false});
  {
    std::vector<std::uint8_t> g(good.size());
    std::uint32_t x = 12345u;
    for (auto& b : g) { x = x * 1664525u + 1013904223u; b = static_cast<std::uint8_t>(x >> 24); }
    out.push_back({"garbage bytes", g, S::ERR_FINGERPRINT, false});
  }
  {
    std::vector<std::uint8_t> g = good;
    g[0] ^= 0x5a;
    out.push_back({"wrong fingerprint", g, S::ERR_FINGERPRINT, false});
  }
  out.push_back({"another type (planner_status_t)", encode(gnep_lcm::planner_status_t{}), S::ERR_FINGERPRINT, false});
  {
    std::vector<std::uint8_t> g = good;  // num_objects = 2^31 - 1 in a small message
    const std::size_t at = 8 + 8 + 8 + 4 + 4 + 1 + static_cast<std::size_t>(object_wire_size());
    g[at] = 0x7f; g[at + 1] = 0xff; g[at + 2] = 0xff; g[at + 3] = 0xff;
    out.push_back({"num_objects 2^31-1 (count over cap)", g, S::ERR_COUNT_OVER_CAP, false});
    g[at] = 0xff;  // -1
    out.push_back({"num_objects -1 (count over cap)", g, S::ERR_COUNT_OVER_CAP, false});
  }
  {
    auto m = valid;
    m.frame_id = std::string(1000, 'f');
    out.push_back({"frame_id of 1000 chars (count over cap)", encode(m), S::ERR_COUNT_OVER_CAP, false});
  }
  {
    std::vector<std::uint8_t> g = good;  // frame_id length 0 (the generated decoder would throw)
    g[24] = g[25] = g[26] = g[27] = 0;
    out.push_back({"frame_id length 0 (garbage)", g, S::ERR_DECODE, false});
  }
  {
    std::vector<std::uint8_t> g = good;
    g.push_back(0);
    out.push_back({"one trailing byte (garbage)", g, S::ERR_DECODE, false});
  }
  {
    std::vector<std::uint8_t> g(70000, 0);
    std::copy(good.begin(), good.end(), g.begin());
    out.push_back({"70000 bytes (over the size cap)", g, S::ERR_TOO_LARGE, false});
  }
  {
    auto m = valid;
    m.ego.x = std::numeric_limits<double>::quiet_NaN();
    out.push_back({"ego.x NaN", encode(m), S::ERR_NON_FINITE, false});
    m = valid;
    m.objects[0].v = std::numeric_limits<double>::infinity();
    out.push_back({"objects[0].v +inf", encode(m), S::ERR_NON_FINITE, false});
    m = valid;
    m.objects[0].length = -1.0;
    out.push_back({"objects[0].length -1 (invalid field)", encode(m), S::ERR_INVALID_FIELD, false});
    m = valid;
    m.has_ego = 0;
    out.push_back({"has_ego false (ego missing)", encode(m), S::ERR_EGO_MISSING, false});
    m = valid;
    m.ego.x = 500.0;
    m.ego.y = 500.0;
    out.push_back({"ego at (500, 500) (off the map)", encode(m), S::ERR_EGO_OFF_MAP, false});
    m = valid;
    m.utime = utime - 5'000'000;
    out.push_back({"utime 5 s old (stale)", encode(m), S::ERR_STALE, false});
    m = valid;
    m.utime = utime + 5'000'000;
    out.push_back({"utime 5 s ahead (future)", encode(m), S::ERR_FUTURE, false});
    m = valid;
    m.seq = last_seq;
    out.push_back({"repeated seq", encode(m), S::ERR_REPEATED_SEQ, true});
    m = valid;
    m.seq = last_seq - 1;
    out.push_back({"out-of-order seq", encode(m), S::ERR_OUT_OF_ORDER, true});
    m = valid;
    m.objects.clear();
    for (int i = 0; i < 65; ++i) m.objects.push_back(make_car(100 + i, 200.0 + i, 200.0, 0.0, 1.0));
    m.num_objects = 65;
    out.push_back({"65 objects (over the capacity of 64)", encode(m), S::ERR_TOO_MANY_OBJECTS, false});
  }
  return out;
}

}  // namespace gnep::lcmd::test
