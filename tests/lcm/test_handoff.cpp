// The latest-value hand-off (the planner gets the newest valid list, every other input becomes a
// note that gets its own status) and the gate's second-publisher detection.
#include "handoff.hpp"
#include "input_gate.hpp"
#include "lcm_test_support.hpp"

#include <catch2/catch.hpp>

#include <chrono>

using namespace gnep;
using namespace gnep::lcmd;
using namespace gnep::lcmd::test;
using S = gnep_lcm::planner_status_t;

namespace {
InputSnapshot header(std::int64_t seq, std::int16_t code) {
  InputSnapshot s;
  s.seq = seq;
  s.code = code;
  s.received = MonoClock::now();
  return s;
}
}  // namespace

TEST_CASE("hand-off: the planner takes the newest valid list, the ones it replaced become notes", "[lcm][handoff]") {
  HandoffQueue q{16};
  std::vector<InputNote> notes(q.note_capacity());
  auto out = std::make_unique<InputSnapshot>();
  int n = 0;
  std::int64_t unreported = 0;
  for (int seq = 1; seq <= 5; ++seq) q.push(header(seq, S::OK), true);
  q.push(header(6, S::ERR_NON_FINITE), false);  // a refused input never replaces the waiting list
  REQUIRE(q.pop_until(*out, notes, n, unreported, MonoClock::now()));
  CHECK(out->seq == 5);
  REQUIRE(n == 5);
  for (int i = 0; i < 4; ++i) {
    CHECK(notes[static_cast<std::size_t>(i)].seq == i + 1);  // oldest first
    CHECK(notes[static_cast<std::size_t>(i)].superseded);
  }
  CHECK(notes[4].seq == 6);
  CHECK_FALSE(notes[4].superseded);
  CHECK(notes[4].code == S::ERR_NON_FINITE);
  CHECK(unreported == 0);
  // Nothing left: a timed wait returns nothing.
  CHECK_FALSE(q.pop_until(*out, notes, n, unreported, MonoClock::now() + std::chrono::milliseconds(5)));
  CHECK(n == 0);
}

TEST_CASE("hand-off: a full note ring overwrites the oldest notes and counts them", "[lcm][handoff]") {
  HandoffQueue q{4};
  std::vector<InputNote> notes(q.note_capacity());
  auto out = std::make_unique<InputSnapshot>();
  int n = 0;
  std::int64_t unreported = 0;
  for (int seq = 1; seq <= 10; ++seq) q.push(header(seq, S::OK), true);  // 9 superseded, ring of 4
  REQUIRE(q.pop_until(*out, notes, n, unreported, MonoClock::now()));
  CHECK(out->seq == 10);
  REQUIRE(n == 4);
  CHECK(notes[0].seq == 6);
  CHECK(notes[3].seq == 9);
  CHECK(unreported == 5);
}

namespace {
std::int16_t gate_code(InputGate& gate, DecodeWorkspace& ws, std::int64_t seq, std::int64_t utime, std::int64_t now,
                       MonoClock::time_point received) {
  const auto bytes = encode(paper_list(seq, utime));
  InputSnapshot s;
  decode_and_check(bytes.data(), static_cast<int>(bytes.size()), ws, s);
  s.received = received;
  gate.check(s, now);
  return s.code;
}
}  // namespace

TEST_CASE("gate: a second stream interleaved with the accepted one is ERR_SECOND_PUBLISHER", "[lcm][handoff]") {
  DecodeWorkspace ws{InboundCaps{}};
  const std::int64_t now = wall_utime();
  const MonoClock::time_point t0 = MonoClock::now();
  auto at = [&](int ms) { return t0 + std::chrono::milliseconds(ms); };
  SECTION("a replay with old utimes beside the live stream") {
    InputGate gate{GateOptions{}};
    std::vector<std::int16_t> replay;
    std::int64_t live = 100;
    for (int i = 0; i < 10; ++i) {  // live at 100 Hz, the replay at 20 Hz
      for (int k = 0; k < 5; ++k) CHECK(gate_code(gate, ws, live++, now, now, at(50 * i + 10 * k)) == S::OK);
      replay.push_back(gate_code(gate, ws, 1 + i, now - 10'000'000, now, at(50 * i + 45)));
    }
    CHECK(replay[0] == S::ERR_STALE);
    CHECK(replay[1] == S::ERR_STALE);
    for (std::size_t i = 2; i < replay.size(); ++i) CHECK(replay[i] == S::ERR_SECOND_PUBLISHER);
    CHECK(gate.second_publisher());
    CHECK(gate.last_seq() == live - 1);  // the live stream keeps the gate
  }
  SECTION("a stray with fresh utimes and lower seqs") {
    InputGate gate{GateOptions{}};
    int foreign = 0;
    std::int64_t live = 1000;
    for (int i = 0; i < 10; ++i) {
      CHECK(gate_code(gate, ws, live++, now, now, at(20 * i)) == S::OK);
      foreign += gate_code(gate, ws, 1 + i, now, now, at(20 * i + 5)) == S::ERR_SECOND_PUBLISHER;
    }
    CHECK(foreign == 8);
  }
  SECTION("a sender whose clock jumps back then forward, 2 s apart, is not a second publisher") {
    InputGate gate{GateOptions{}};
    std::int64_t seq = 1;
    int ms = 0;
    for (int i = 0; i < 20; ++i, ms += 10) CHECK(gate_code(gate, ws, seq++, now, now, at(ms)) == S::OK);
    for (int i = 0; i < 50; ++i, ms += 10) CHECK(gate_code(gate, ws, seq++, now - 5'000'000, now, at(ms)) == S::ERR_STALE);
    for (int i = 0; i < 200; ++i, ms += 10) CHECK(gate_code(gate, ws, seq++, now, now, at(ms)) == S::OK);
    for (int i = 0; i < 50; ++i, ms += 10) CHECK(gate_code(gate, ws, seq++, now + 5'000'000, now, at(ms)) == S::ERR_FUTURE);
    CHECK(gate_code(gate, ws, seq++, now, now, at(ms)) == S::OK);
    CHECK_FALSE(gate.second_publisher());
  }
}
