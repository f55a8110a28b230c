#include "inbound.hpp"

#include <gnep_lcm/planner_status_t.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>

namespace gnep::lcmd {

using Status = gnep_lcm::planner_status_t;

std::int64_t wall_utime() noexcept {
  using namespace std::chrono;
  return duration_cast<microseconds>(system_clock::now().time_since_epoch()).count();
}

namespace {

// LCM's wire format is big-endian.
std::int64_t read_i64(const std::uint8_t* p) noexcept {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | p[i];
  return static_cast<std::int64_t>(v);
}
std::int32_t read_i32(const std::uint8_t* p) noexcept {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v = (v << 8) | p[i];
  return static_cast<std::int32_t>(v);
}

void reject(InputSnapshot& out, std::int16_t code, const char* detail) noexcept {
  out.code = code;
  out.detail = detail;
}

bool finite_object(const gnep_lcm::object_t& o) noexcept {
  bool ok = std::isfinite(o.x) && std::isfinite(o.y) && std::isfinite(o.yaw) && std::isfinite(o.v) &&
            std::isfinite(o.a) && std::isfinite(o.length) && std::isfinite(o.width) &&
            std::isfinite(o.existence_probability) && std::isfinite(o.yaw_variance) && std::isfinite(o.v_variance);
  for (double c : o.position_covariance) ok = ok && std::isfinite(c);
  return ok;
}

// Ranges of finite fields; nullptr when fine, else the name of the offending field.
const char* invalid_field(const gnep_lcm::object_t& o, double max_abs_coord) noexcept {
  if (o.classification < gnep_lcm::object_t::CLASS_UNKNOWN || o.classification > gnep_lcm::object_t::CLASS_PEDESTRIAN)
    return "classification: not one of CLASS_*";
  if (std::fabs(o.x) > max_abs_coord || std::fabs(o.y) > max_abs_coord) return "x, y: beyond the map's extent";
  if (o.v < 0.0 || o.v > 70.0) return "v: must be in [0, 70] m/s";
  if (std::fabs(o.a) > 20.0) return "a: |a| must be <= 20 m/s^2";
  if (!(o.length > 0.0 && o.length <= 30.0) || !(o.width > 0.0 && o.width <= 5.0))
    return "length, width: must be in (0, 30] and (0, 5] m";
  if (o.existence_probability < 0.0 || o.existence_probability > 1.0) return "existence_probability: must be in [0, 1]";
  if (o.position_covariance[0] < 0.0 || o.position_covariance[3] < 0.0 || o.yaw_variance < 0.0 || o.v_variance < 0.0)
    return "variances: must be >= 0";
  return nullptr;
}

TrackedObject tracked(const gnep_lcm::object_t& o) noexcept {
  TrackedObject t;
  t.id = o.id;
  t.classification = o.classification;
  t.x = o.x; t.y = o.y; t.yaw = o.yaw; t.v = o.v; t.a = o.a;
  t.length = o.length; t.width = o.width;
  return t;
}

}  // namespace

int object_wire_size() noexcept {
  static const int size = gnep_lcm::object_t{}._getEncodedSizeNoHash();
  return size;
}

DecodeWorkspace::DecodeWorkspace(const InboundCaps& caps) : caps_(caps) {
  caps_.max_objects = std::clamp(caps_.max_objects, 0, kMaxObjectsHard);
  msg_.objects.reserve(static_cast<std::size_t>(kMaxObjectsHard));
  msg_.frame_id.reserve(static_cast<std::size_t>(caps_.max_frame_id) + 1);
}

void decode_and_check(const void* data, int size, DecodeWorkspace& ws, InputSnapshot& out) noexcept {
  const InboundCaps& caps = ws.caps();
  const auto* p = static_cast<const std::uint8_t*>(data);
  out.code = Status::OK;
  out.detail = "";
  out.seq = -1;
  out.utime = 0;
  out.has_ego = false;
  out.num_objects = 0;

  // Fixed prefix: fingerprint (8), utime (8), seq (8), frame_id length (4).
  constexpr int kPrefix = 28;
  const bool fingerprint_ok =
      data != nullptr && size >= 8 && read_i64(p) == gnep_lcm::object_list_t::getHash();
  if (fingerprint_ok && size >= kPrefix) {
    out.utime = read_i64(p + 8);
    out.seq = read_i64(p + 16);
  }
  if (size > caps.max_bytes) return reject(out, Status::ERR_TOO_LARGE, "message exceeds --max-bytes");
  if (data == nullptr || size < 8) return reject(out, Status::ERR_TRUNCATED, "shorter than a fingerprint");
  if (!fingerprint_ok) return reject(out, Status::ERR_FINGERPRINT, "not an object_list_t (fingerprint differs)");
  if (size < kPrefix) return reject(out, Status::ERR_TRUNCATED, "ends inside the header");

  // frame_id: int32 length including the terminating NUL, then the bytes.
  const std::int32_t frame_len = read_i32(p + 24);
  if (frame_len < 1) return reject(out, Status::ERR_DECODE, "frame_id: string length < 1");
  if (frame_len > caps.max_frame_id + 1) return reject(out, Status::ERR_COUNT_OVER_CAP, "frame_id: longer than its cap");
  std::int64_t pos = kPrefix + static_cast<std::int64_t>(frame_len);
  const int obj = object_wire_size();
  if (pos + 1 + obj + 4 > size) return reject(out, Status::ERR_TRUNCATED, "ends before num_objects");
  if (p[pos - 1] != 0) return reject(out, Status::ERR_DECODE, "frame_id: not NUL-terminated");
  if (p[pos] > 1) return reject(out, Status::ERR_DECODE, "has_ego: not a boolean");
  pos += 1 + obj;
  const std::int32_t n = read_i32(p + pos);
  pos += 4;
  if (n < 0 || n > kMaxObjectsHard || static_cast<std::int64_t>(n) * obj > caps.max_bytes)
    return reject(out, Status::ERR_COUNT_OVER_CAP, "num_objects: negative or beyond any message's size");
  const std::int64_t expected = pos + static_cast<std::int64_t>(n) * obj;
  if (expected > size) return reject(out, Status::ERR_TRUNCATED, "ends inside objects[]");
  if (expected < size) return reject(out, Status::ERR_DECODE, "trailing bytes after objects[]");
  if (n > caps.max_objects) return reject(out, Status::ERR_TOO_MANY_OBJECTS, "num_objects exceeds --max-objects");

  // The counts fit: the generated decoder cannot allocate beyond the reserved capacity now.
  gnep_lcm::object_list_t& msg = ws.message();
  int used = -1;
  try {
    used = msg.decode(data, 0, size);
  } catch (const std::exception&) {
    used = -1;
  }
  if (used != size) return reject(out, Status::ERR_DECODE, "the generated decoder refused the bytes");

  if (msg.has_ego && !finite_object(msg.ego)) return reject(out, Status::ERR_NON_FINITE, "ego: a NaN or infinite field");
  for (int i = 0; i < msg.num_objects; ++i)
    if (!finite_object(msg.objects[i])) return reject(out, Status::ERR_NON_FINITE, "objects[]: a NaN or infinite field");
  if (msg.has_ego) {
    if (const char* why = invalid_field(msg.ego, caps.max_abs_coord)) return reject(out, Status::ERR_INVALID_FIELD, why);
  }
  for (int i = 0; i < msg.num_objects; ++i) {
    if (const char* why = invalid_field(msg.objects[i], caps.max_abs_coord))
      return reject(out, Status::ERR_INVALID_FIELD, why);
    for (int j = 0; j < i; ++j)
      if (msg.objects[j].id == msg.objects[i].id) return reject(out, Status::ERR_INVALID_FIELD, "objects[]: repeated id");
    if (msg.has_ego && msg.objects[i].id == msg.ego.id)
      return reject(out, Status::ERR_INVALID_FIELD, "objects[]: the ego's id");
  }
  if (!msg.has_ego) return reject(out, Status::ERR_EGO_MISSING, "has_ego is false");

  out.has_ego = true;
  out.ego = tracked(msg.ego);
  out.num_objects = msg.num_objects;
  for (int i = 0; i < msg.num_objects; ++i) out.objects[static_cast<std::size_t>(i)] = tracked(msg.objects[i]);
}

}  // namespace gnep::lcmd
