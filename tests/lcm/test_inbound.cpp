// The receive path: every bad input gets its own code from decode_and_check / InputGate (or the
// planner, for an ego off the map), and a valid list passes with its fields copied.
#include "input_gate.hpp"
#include "lcm_test_support.hpp"
#include "planner.hpp"

#include <gnep_lcm/trajectory_t.hpp>

#include <catch2/catch.hpp>

#include <set>

using namespace gnep;
using namespace gnep::lcmd;
using namespace gnep::lcmd::test;
using S = gnep_lcm::planner_status_t;

namespace {
InputSnapshot check(const std::vector<std::uint8_t>& bytes, DecodeWorkspace& ws, InputGate& gate, std::int64_t now) {
  InputSnapshot s;
  decode_and_check(bytes.data(), static_cast<int>(bytes.size()), ws, s);
  gate.check(s, now);
  return s;
}
}  // namespace

TEST_CASE("a valid object list passes and is copied", "[lcm][inbound]") {
  DecodeWorkspace ws{InboundCaps{}};
  InputGate gate{GateOptions{}};
  const std::int64_t now = wall_utime();
  const auto m = paper_list(7, now);
  const InputSnapshot s = check(encode(m), ws, gate, now);
  CHECK(s.code == S::OK);
  CHECK(s.seq == 7);
  CHECK(s.utime == now);
  REQUIRE(s.has_ego);
  CHECK(s.ego.x == m.ego.x);
  REQUIRE(s.num_objects == 1);
  CHECK(s.objects[0].id == 2);
  CHECK(s.objects[0].v == 7.5);
}

TEST_CASE("every bad input gets its own code", "[lcm][inbound]") {
  const InboundCaps caps;  // 64 objects, 64 KiB, 63-char frame_id
  const std::int64_t now = wall_utime();
  std::set<int> codes;
  for (const BadInput& bad : bad_inputs(10, now, 5)) {
    DYNAMIC_SECTION(bad.name) {
      DecodeWorkspace ws{caps};
      InputGate gate{GateOptions{}};
      if (bad.needs_gate_state) {  // lists 4 and 5 accepted just before
        REQUIRE(check(encode(paper_list(4, now)), ws, gate, now).code == S::OK);
        REQUIRE(check(encode(paper_list(5, now)), ws, gate, now).code == S::OK);
      }
      InputSnapshot s = check(bad.bytes, ws, gate, now);
      if (bad.code == S::ERR_EGO_OFF_MAP) {  // only the map can tell: the planner's check
        REQUIRE(s.code == S::OK);
        std::string error;
        PlannerOptions po;
        po.ego_strategies = po.opp_strategies = 8;
        auto planner = Planner::create(po, &error);
        REQUIRE(planner);
        auto out = std::make_unique<PlanOutcome>();
        planner->plan(s, MonoClock::now() + std::chrono::milliseconds(100), *out);
        CHECK(out->code == S::ERR_EGO_OFF_MAP);
        CHECK_FALSE(out->ego_matched);
        CHECK(out->ego_plan.type == gnep_lcm::trajectory_t::TYPE_FALLBACK);  // the minimum-risk stop
      } else {
        CHECK(s.code == bad.code);
        CHECK(s.detail != nullptr);
      }
    }
    codes.insert(bad.code);
  }
  // One distinct code per kind of failure the issue names (decode-level kinds share none).
  CHECK(codes.size() >= 14);
}

TEST_CASE("a stale, repeated or out-of-order list does not move the sequence gate", "[lcm][inbound]") {
  DecodeWorkspace ws{InboundCaps{}};
  InputGate gate{GateOptions{}};
  const std::int64_t now = wall_utime();
  CHECK(check(encode(paper_list(10, now)), ws, gate, now).code == S::OK);
  CHECK(check(encode(paper_list(10, now)), ws, gate, now).code == S::ERR_REPEATED_SEQ);
  CHECK(check(encode(paper_list(9, now)), ws, gate, now).code == S::ERR_OUT_OF_ORDER);
  CHECK(check(encode(paper_list(11, now - 1'000'000)), ws, gate, now).code == S::ERR_STALE);
  CHECK(gate.last_seq() == 10);
  CHECK(check(encode(paper_list(11, now)), ws, gate, now).code == S::OK);
  CHECK(gate.last_seq() == 11);
}

TEST_CASE("a restarted sender is accepted again after the seq reset time", "[lcm][inbound]") {
  DecodeWorkspace ws{InboundCaps{}};
  GateOptions go;
  go.seq_reset_ms = 1000.0;
  InputGate gate{go};
  const std::int64_t now = wall_utime();
  CHECK(check(encode(paper_list(500, now)), ws, gate, now).code == S::OK);
  CHECK(check(encode(paper_list(1, now + 500'000)), ws, gate, now + 500'000).code == S::ERR_OUT_OF_ORDER);
  CHECK(check(encode(paper_list(1, now + 1'500'000)), ws, gate, now + 1'500'000).code == S::OK);
}

TEST_CASE("the capacity is configurable and the hard cap holds", "[lcm][inbound]") {
  InboundCaps caps;
  caps.max_objects = 2;
  DecodeWorkspace ws{caps};
  InputGate gate{GateOptions{}};
  const std::int64_t now = wall_utime();
  auto m = paper_list(1, now);
  m.objects.push_back(make_car(3, 100.0, 100.0, 0.0, 1.0));
  m.num_objects = 2;
  CHECK(check(encode(m), ws, gate, now).code == S::OK);
  m.objects.push_back(make_car(4, 110.0, 100.0, 0.0, 1.0));
  m.num_objects = 3;
  m.seq = 2;
  CHECK(check(encode(m), ws, gate, now).code == S::ERR_TOO_MANY_OBJECTS);
  InboundCaps huge;
  huge.max_objects = 100000;
  CHECK(DecodeWorkspace{huge}.caps().max_objects == kMaxObjectsHard);
}

TEST_CASE("repeated object ids and an object with the ego's id are refused", "[lcm][inbound]") {
  DecodeWorkspace ws{InboundCaps{}};
  InputGate gate{GateOptions{}};
  const std::int64_t now = wall_utime();
  auto m = paper_list(1, now);
  m.objects.push_back(m.objects[0]);
  m.num_objects = 2;
  CHECK(check(encode(m), ws, gate, now).code == S::ERR_INVALID_FIELD);
  m = paper_list(2, now);
  m.objects[0].id = m.ego.id;
  CHECK(check(encode(m), ws, gate, now).code == S::ERR_INVALID_FIELD);
}
