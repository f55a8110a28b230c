// Allocation-free proof: global operator new/delete replaced by counting versions
// (tests/support/counting_allocator.hpp, this binary only). Armed around warm planning cycles,
// publishing and the receive path, and around a running daemon (both its threads) on memq://;
// every count must be zero. LCM's own C code
// (malloc in the memq queue) is not C++ and not counted. Skipped under sanitizers, which
// replace the allocator themselves.
#include "daemon.hpp"
#include "counting_allocator.hpp"
#include "lcm_test_support.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <thread>

using gnep_testing::AllocationScope;
using namespace gnep;
using namespace gnep::lcmd;
using namespace gnep::lcmd::test;
using S = gnep_lcm::planner_status_t;

namespace {

#ifdef GNEP_SANITIZED
#define SKIP_UNDER_SANITIZERS()                                                                       \
  do {                                                                                                \
    WARN("skipped: built with sanitizers (GNEP_SANITIZED), which replace the allocator");            \
    return;                                                                                           \
  } while (0)
#else
#define SKIP_UNDER_SANITIZERS() (void)0
#endif

// Encoded lists of a drive through paper case 1 (ego and opponent advancing), with ego-alone and
// off-map lists mixed in.
std::vector<std::vector<std::uint8_t>> drive(int n, std::int64_t first_seq) {
  std::vector<std::vector<std::uint8_t>> out;
  for (int i = 0; i < n; ++i) {
    const double t = 0.05 * i;
    auto m = paper_list(first_seq + i, kNow, 20.0 + 6.0 * t, 6.0, 25.0 + 6.5 * t, 6.5, i % 5 != 4);
    if (i % 17 == 16) { m.ego.x = 400.0; m.ego.y = 400.0; }
    out.push_back(encode(m));
  }
  return out;
}

class NullSink final : public PublishSink {
 public:
  int publish(const char*, const void*, int size) noexcept override { bytes += size; return 0; }
  long bytes = 0;
};

}  // namespace

TEST_CASE("a warm planning cycle allocates nothing", "[lcm][alloc]") {
  SKIP_UNDER_SANITIZERS();
  std::string error;
  auto planner = Planner::create(PlannerOptions{}, &error);  // 50 x 50, the daemon's default
  REQUIRE(planner);
  DecodeWorkspace ws{InboundCaps{}};
  auto in = std::make_unique<InputSnapshot>();
  auto out = std::make_unique<PlanOutcome>();
  auto prediction = std::make_unique<PlanTrajectory>();
  NullSink sink;
  Publisher pub(sink, "T", "P", "S");
  const auto lists = drive(60, 1);
  auto cycle = [&](const std::vector<std::uint8_t>& bytes) {
    decode_and_check(bytes.data(), static_cast<int>(bytes.size()), ws, *in);
    in->received = MonoClock::now();
    planner->plan(*in, MonoClock::now() + std::chrono::milliseconds(200), *out);
    if (out->has_ego_plan) pub.publish_trajectory(out->ego_plan);
    for (int q = 0; q < out->num_predictions; ++q) {
      planner->prediction(q, *in, *prediction);
      pub.publish_prediction(*prediction);
    }
    StatusFields st;
    st.code = out->code;
    st.message = out->message.data();
    pub.publish_status(st);
  };
  for (int i = 0; i < 10; ++i) cycle(lists[static_cast<std::size_t>(i)]);  // warm-up
  long allocations = 0;
  int planned = 0;
  {
    AllocationScope armed;
    for (int i = 10; i < 60; ++i) {
      cycle(lists[static_cast<std::size_t>(i)]);
      planned += out->has_ego_plan;
    }
    allocations = armed.count();
  }
  std::printf("alloc: %ld allocations over 50 warm planning cycles (%d with a plan, solver %s)\n", allocations,
              planned, planner->solver_name());
  CHECK(planned > 20);
  CHECK(allocations == 0);
}

TEST_CASE("the receive path allocates nothing, whatever the bytes", "[lcm][alloc]") {
  SKIP_UNDER_SANITIZERS();
  DecodeWorkspace ws{InboundCaps{}};
  InputGate gate{GateOptions{}};
  auto s = std::make_unique<InputSnapshot>();
  const auto bad = bad_inputs(100, kNow, 99);
  const auto good = drive(10, 1);
  long allocations = 0;
  {
    AllocationScope armed;
    for (const auto& g : good) {
      decode_and_check(g.data(), static_cast<int>(g.size()), ws, *s);
      gate.check(*s, wall_utime());
    }
    for (const BadInput& b : bad) {
      decode_and_check(b.bytes.data(), static_cast<int>(b.bytes.size()), ws, *s);
      gate.check(*s, wall_utime());
    }
    allocations = armed.count();
  }
  std::printf("alloc: %ld allocations decoding %zu valid and %zu bad inputs\n", allocations, good.size(), bad.size());
  CHECK(allocations == 0);
}

namespace {
std::atomic<long> g_answers{0};
void count_answer(const lcm_recv_buf_t*, const char*, void*) { g_answers++; }
}  // namespace

TEST_CASE("a running daemon allocates nothing per list after warm-up (both threads)", "[lcm][alloc]") {
  SKIP_UNDER_SANITIZERS();
  lcm_t* lcm = lcm_create("memq://");
  REQUIRE(lcm != nullptr);
  DaemonConfig config;
  config.plan_hold_ms = 0.0;  // refused inputs get fallbacks too: that path is measured as well
  std::string error;
  auto daemon = Daemon::create(config, &error, lcm);
  REQUIRE(daemon);
  lcm_subscribe(lcm, "GNEP_STATUS", &count_answer, nullptr);
  std::atomic<bool> stop{false};
  std::thread runner([&] { daemon->run(stop); });
  auto send_and_wait = [&](std::vector<std::uint8_t>& bytes, bool fresh) {
    // A valid list gets a fresh utime (bytes 8..15, big-endian) in place: no allocation, not stale.
    const std::uint64_t now = static_cast<std::uint64_t>(wall_utime());
    if (fresh)
      for (int i = 0; i < 8; ++i) bytes[8 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(now >> (56 - 8 * i));
    const long before = g_answers.load();
    lcm_publish(lcm, "GNEP_OBJECT_LIST", bytes.data(), static_cast<unsigned>(bytes.size()));
    for (int i = 0; i < 2000 && g_answers.load() == before; ++i) std::this_thread::sleep_for(std::chrono::microseconds(500));
  };
  auto warm = drive(20, 1);
  for (auto& b : warm) send_and_wait(b, true);
  // Lists are encoded before arming; a bad input every few lists.
  auto lists = drive(100, 21);
  const auto bad = bad_inputs(1000, kNow, 0);
  std::vector<std::pair<std::vector<std::uint8_t>, bool>> sequence;  // bytes, valid
  for (std::size_t i = 0; i < lists.size(); ++i) {
    sequence.emplace_back(lists[i], true);
    if (i % 10 == 5) sequence.emplace_back(bad[(i / 10) % 12].bytes, false);  // decode-level refusals
  }
  const long answers_before = g_answers.load();
  long allocations = 0;
  {
    AllocationScope armed;
    for (auto& [bytes, valid] : sequence) send_and_wait(bytes, valid);
    allocations = armed.count();
  }
  const long answers = g_answers.load() - answers_before;
  stop = true;
  runner.join();
  std::printf("alloc: %ld allocations in the daemon over %zu inputs (%ld statuses): %s\n", allocations,
              sequence.size(), answers, daemon->summary().c_str());
  daemon.reset();
  lcm_destroy(lcm);
  CHECK(answers == static_cast<long>(sequence.size()));
  CHECK(allocations == 0);
}

namespace {
// Writes utime (bytes 8..15) and seq (16..23) of an encoded object_list_t in place, big-endian.
void patch(std::vector<std::uint8_t>& bytes, std::int64_t utime, std::int64_t seq) {
  const auto u = static_cast<std::uint64_t>(utime), s = static_cast<std::uint64_t>(seq);
  for (int i = 0; i < 8; ++i) {
    bytes[8 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(u >> (56 - 8 * i));
    bytes[16 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(s >> (56 - 8 * i));
  }
}
}  // namespace

TEST_CASE("a running daemon allocates nothing through bursts, stale, shifted and foreign lists, and its watchdog",
          "[lcm][alloc]") {
  SKIP_UNDER_SANITIZERS();
  lcm_t* lcm = lcm_create("memq://");
  REQUIRE(lcm != nullptr);
  DaemonConfig config;
  config.plan_hold_ms = 0.0;  // refusals publish fallbacks too
  std::string error;
  auto daemon = Daemon::create(config, &error, lcm);
  REQUIRE(daemon);
  g_answers = 0;
  lcm_subscribe(lcm, "GNEP_STATUS", &count_answer, nullptr);
  std::atomic<bool> stop{false};
  std::thread runner([&] { daemon->run(stop); });
  auto lists = drive(300, 1);
  std::int64_t seq = 1;
  auto send = [&](std::vector<std::uint8_t>& bytes, std::int64_t shift_us, std::int64_t s) {
    patch(bytes, wall_utime() + shift_us, s);
    lcm_publish(lcm, "GNEP_OBJECT_LIST", bytes.data(), static_cast<unsigned>(bytes.size()));
  };
  auto wait_for = [&](long answers) {
    for (int i = 0; i < 4000 && g_answers.load() < answers; ++i) std::this_thread::sleep_for(std::chrono::microseconds(500));
  };
  // Warm-up through every path once.
  for (int i = 0; i < 20; ++i) {
    send(lists[static_cast<std::size_t>(i)], 0, seq++);
    wait_for(i + 1);
  }
  long expected = g_answers.load();
  for (std::size_t i = 0; i < 100; ++i) send(lists[i], 0, seq++);
  expected += 100;
  wait_for(expected);
  long allocations = 0;
  {
    AllocationScope armed;
    for (std::size_t i = 0; i < 200; ++i) send(lists[i], 0, seq++);  // a burst: planned on the newest
    expected += 200;
    wait_for(expected);
    for (std::size_t i = 0; i < 20; ++i) {  // a stray replay beside the live stream
      send(lists[i], 0, seq++);
      send(lists[i + 1], -10'000'000, static_cast<std::int64_t>(i) + 1);
      expected += 2;
      wait_for(expected);
    }
    for (std::size_t i = 0; i < 20; ++i) {  // a stray with fresh utimes and low seqs
      send(lists[i], 0, seq++);
      send(lists[i + 1], 0, static_cast<std::int64_t>(i) + 1);
      expected += 2;
      wait_for(expected);
    }
    for (std::size_t i = 0; i < 20; ++i) {  // the sender's clock back, then forward 5 s
      send(lists[i], i < 10 ? -5'000'000 : 5'000'000, seq++);
      wait_for(++expected);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(700));  // the watchdog fires
    expected = g_answers.load();
    for (std::size_t i = 0; i < 20; ++i) {
      send(lists[i], 0, seq++);
      wait_for(++expected);
    }
    allocations = armed.count();
  }
  stop = true;
  runner.join();
  const DaemonCounters c = daemon->counters();
  std::printf("alloc: %ld allocations in the daemon through faults: %s\n", allocations, daemon->summary().c_str());
  daemon.reset();
  lcm_destroy(lcm);
  CHECK(c.superseded > 0);
  CHECK(c.second_publisher > 0);
  CHECK(c.watchdog >= 1);
  CHECK(c.by_code[S::ERR_STALE] > 0);
  CHECK(c.by_code[S::ERR_FUTURE] == 10);
  CHECK(allocations == 0);
}
