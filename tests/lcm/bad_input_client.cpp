// Sends every bad input over real LCM (udpm, in the test's network namespace) to a running
// gnep-lcmd, one at a time between valid lists, and checks each status code; then floods it with
// random bytes and checks that valid lists are still answered. Prints one line per bad input.
// Exit code 0 when all checks hold.
#include "lcm_test_support.hpp"

#include <gnep_lcm/trajectory_t.hpp>

#include <lcm/lcm.h>

#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

using namespace gnep;
using namespace gnep::lcmd;
using namespace gnep::lcmd::test;
using S = gnep_lcm::planner_status_t;
using T = gnep_lcm::trajectory_t;

namespace {

std::vector<S> g_statuses;
std::vector<T> g_trajectories;

template <class Msg>
void on(const lcm_recv_buf_t* rbuf, const char*, void* user) {
  Msg m;
  if (m.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) == static_cast<int>(rbuf->data_size))
    static_cast<std::vector<Msg>*>(user)->push_back(m);
}

// Handles until a non-watchdog status after index `from` arrives (5 s); returns its index or -1.
int next_status(lcm_t* lcm, std::size_t from) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (std::chrono::steady_clock::now() < until) {
    for (std::size_t i = from; i < g_statuses.size(); ++i)
      if (g_statuses[i].code != S::ERR_WATCHDOG) return static_cast<int>(i);
    lcm_handle_timeout(lcm, 20);
  }
  return -1;
}

void pump(lcm_t* lcm, int ms) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
  while (std::chrono::steady_clock::now() < until) lcm_handle_timeout(lcm, 10);
}

int g_failures = 0;
void expect(bool ok, const char* what) {
  if (!ok) {
    ++g_failures;
    std::printf("FAILED: %s\n", what);
  }
}

void publish(lcm_t* lcm, const std::vector<std::uint8_t>& bytes) {
  lcm_publish(lcm, "GNEP_OBJECT_LIST", bytes.data(), static_cast<unsigned>(bytes.size()));
}

// A valid list must get a status with a plan code and a NORMAL (or FALLBACK) trajectory.
void valid_round_trip(lcm_t* lcm, std::int64_t seq) {
  const std::size_t s0 = g_statuses.size();
  publish(lcm, encode(paper_list(seq, kNow)));
  const int i = next_status(lcm, s0);
  expect(i >= 0, "a valid list got a status");
  if (i < 0) return;
  expect(g_statuses[static_cast<std::size_t>(i)].source_seq == seq, "the status answers the valid list");
  expect(g_statuses[static_cast<std::size_t>(i)].code < 100, "the valid list was planned");
  pump(lcm, 5);
  bool traj = false;
  for (const T& t : g_trajectories) traj |= t.source_seq == seq;
  expect(traj, "the valid list got a trajectory");
}

}  // namespace

int main() {
  lcm_t* lcm = lcm_create(nullptr);  // LCM_DEFAULT_URL
  if (lcm == nullptr) {
    std::printf("lcm_create failed\n");
    return 1;
  }
  lcm_subscribe(lcm, "GNEP_STATUS", &on<S>, &g_statuses);
  lcm_subscribe(lcm, "GNEP_TRAJECTORY", &on<T>, &g_trajectories);
  pump(lcm, 300);

  // Before any valid list: a refused input gets its code and an ESTOP (no ego state known).
  {
    const std::size_t s0 = g_statuses.size();
    publish(lcm, bad_inputs(1, kNow, 0)[0].bytes);
    const int i = next_status(lcm, s0);
    expect(i >= 0 && g_statuses[static_cast<std::size_t>(i)].code == S::ERR_TRUNCATED, "first input: ERR_TRUNCATED");
    expect(i >= 0 && g_statuses[static_cast<std::size_t>(i)].trajectory_type == T::TYPE_ESTOP,
           "first input: ESTOP published");
    std::printf("%-42s -> code %d, trajectory type %d (before any valid list)\n", "truncated (half the bytes)",
                i >= 0 ? g_statuses[static_cast<std::size_t>(i)].code : -1,
                i >= 0 ? g_statuses[static_cast<std::size_t>(i)].trajectory_type : -9);
  }

  std::int64_t seq = 1;
  const std::size_t kinds = bad_inputs(1, kNow, 0).size();
  for (std::size_t k = 0; k < kinds; ++k) {
    valid_round_trip(lcm, seq);
    const std::int64_t last = seq++;
    const BadInput bad = bad_inputs(seq, kNow, last)[k];
    if (!bad.needs_gate_state) ++seq;
    const std::size_t s0 = g_statuses.size();
    publish(lcm, bad.bytes);
    const int i = next_status(lcm, s0);
    const int got = i >= 0 ? g_statuses[static_cast<std::size_t>(i)].code : -1;
    std::printf("%-42s -> code %d (expected %d), trajectory type %d: %s\n", bad.name.c_str(), got, bad.code,
                i >= 0 ? g_statuses[static_cast<std::size_t>(i)].trajectory_type : -9,
                i >= 0 ? g_statuses[static_cast<std::size_t>(i)].message.c_str() : "no answer");
    expect(got == bad.code, bad.name.c_str());
  }

  // A flood of 500 random messages (some with a valid fingerprint), then valid lists again.
  std::mt19937_64 rng(7);
  const auto good = encode(paper_list(seq, kNow));
  for (int f = 0; f < 500; ++f) {
    std::vector<std::uint8_t> g = good;
    g.resize(rng() % (good.size() + 64));
    for (std::size_t b = (f % 2 == 0 ? 0 : 8); b < g.size(); ++b)
      if (rng() % 4 == 0) g[b] = static_cast<std::uint8_t>(rng());
    publish(lcm, g);
  }
  ++seq;
  pump(lcm, 1500);
  for (int r = 0; r < 20; ++r) valid_round_trip(lcm, seq++);
  std::printf("after a flood of 500 random messages: 20 valid lists answered (%d failures in total)\n", g_failures);
  lcm_destroy(lcm);
  return g_failures == 0 ? 0 : 1;
}
