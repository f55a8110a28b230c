// A client that puts a running gnep-lcmd (over udpm, in the test's network namespace) through one
// fault and checks what must hold through it. Modes:
//   overload         nominal 100 Hz lists with bursts of 1000 lists sent as fast as possible
//   stall            nominal 100 Hz while the script SIGSTOPs / SIGCONTs the daemon (--gaps N)
//   clock            the sender's utime jumps back 5 s for 1 s, later forward 5 s for 1 s
//   two-publishers   a stray replay (old utimes), then a stray with fresh utimes and low seqs,
//                    beside the live stream
// Always checked: every list gets exactly one status; trajectories come in list order; no NORMAL
// plan is made from a list older than --stale-ms when its solve started (judged from the status:
// publish time - list utime - solve time). Exit 0 when every check holds.
#include "lcm_test_support.hpp"
#include "statistics.hpp"

#include <gnep_lcm/trajectory_t.hpp>

#include <lcm/lcm.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <string>
#include <thread>
#include <vector>

using namespace gnep;
using namespace gnep::lcmd;
using namespace gnep::lcmd::test;
using S = gnep_lcm::planner_status_t;
using T = gnep_lcm::trajectory_t;
using Clock = std::chrono::steady_clock;

namespace {

struct Sent {
  Clock::time_point at;
  std::int64_t utime = 0;
  int kind = 0;  // 0 live; 1 shifted back; 2 shifted forward; 3 stray replay; 4 stray fresh
  int statuses = 0, trajectories = 0;
  S status;
  Clock::time_point answered{};
  double latency_ms = -1.0;  // list sent -> its NORMAL trajectory received
};

struct Received {
  Clock::time_point at;
  bool is_status;
  S status;
  T trajectory;
};

std::map<std::int64_t, Sent> g_sent;
std::vector<Received> g_log;
int g_failures = 0;

void expect(bool ok, const std::string& what) {
  if (!ok) {
    ++g_failures;
    std::printf("FAILED: %s\n", what.c_str());
  }
}

void on_status(const lcm_recv_buf_t* rbuf, const char*, void*) {
  S m;
  if (m.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) != static_cast<int>(rbuf->data_size)) return;
  const auto now = Clock::now();
  g_log.push_back(Received{now, true, m, T{}});
  auto it = g_sent.find(m.source_seq);
  if (it != g_sent.end() && it->second.statuses++ == 0) {
    it->second.status = m;
    it->second.answered = now;
  }
}

void on_trajectory(const lcm_recv_buf_t* rbuf, const char*, void*) {
  T m;
  if (m.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) != static_cast<int>(rbuf->data_size)) return;
  const auto now = Clock::now();
  g_log.push_back(Received{now, false, S{}, m});
  auto it = g_sent.find(m.source_seq);
  if (it != g_sent.end() && it->second.trajectories++ == 0 && m.type == T::TYPE_NORMAL)
    it->second.latency_ms = std::chrono::duration<double, std::milli>(now - it->second.at).count();
}

struct Client {
  lcm_t* lcm;
  std::int64_t live_seq = 1000;

  void send(std::int64_t seq, std::int64_t utime, int kind) {
    // A drive through paper case 1, repeating every 200 lists.
    const double k = 0.05 * static_cast<double>(seq % 200);
    const auto bytes = encode(paper_list(seq, utime, 20.0 + k, 7.0, 25.0 + k, 7.5));
    Sent& s = g_sent[seq];
    s = Sent{};
    s.at = Clock::now();
    s.utime = utime;
    s.kind = kind;
    lcm_publish(lcm, "GNEP_OBJECT_LIST", bytes.data(), static_cast<unsigned>(bytes.size()));
  }
  void live(std::int64_t shift_us = 0, int kind = 0) { send(live_seq++, wall_utime() + shift_us, kind); }
  void pump(double ms) {
    const auto until = Clock::now() + std::chrono::microseconds(static_cast<long>(ms * 1000.0));
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now()).count();
      if (left <= 0) break;
      lcm_handle_timeout(lcm, static_cast<int>(std::min<long long>(left, 10)));
    }
  }
  // Nominal lists at `hz` for `seconds`; `each` may send extra messages between them.
  template <class F>
  void nominal(double seconds, double hz, F each) {
    const int n = static_cast<int>(seconds * hz);
    for (int i = 0; i < n; ++i) {
      each(i);
      pump(1000.0 / hz);
    }
  }
  void nominal(double seconds, double hz = 100.0) {
    nominal(seconds, hz, [&](int) { live(); });
  }
};

// apps/common/statistics.hpp's definition; 0 when nothing was measured.
double percentile(const std::vector<double>& v, double p) { return v.empty() ? 0.0 : gnep_stats::percentile(v, p); }

}  // namespace

int main(int argc, char** argv) {
  std::string mode;
  double stale_ms = 250.0, deadline_ms = 40.0, seconds = 6.0;
  int gaps = 0, bursts = 3;
  bool timing = true;
  CLI::App app{"fault client of gnep-lcmd (tests/lcm)"};
  app.add_option("mode", mode, "overload | stall | clock | two-publishers")->required()
      ->check(CLI::IsMember({"overload", "stall", "clock", "two-publishers"}));
  app.add_option("--stale-ms", stale_ms, "the daemon's --stale-ms")->capture_default_str();
  app.add_option("--deadline-ms", deadline_ms, "the daemon's --deadline-ms")->capture_default_str();
  app.add_option("--seconds", seconds, "stall: how long to send nominal lists")->capture_default_str();
  app.add_option("--gaps", gaps, "stall: silences of the daemon the script makes (SIGSTOP)")->capture_default_str();
  app.add_option("--bursts", bursts, "overload: bursts of 1000 lists")->capture_default_str();
  app.add_option("--timing-checks", timing, "false: report, not assert, what depends on the machine's speed "
                 "(sanitizer builds)")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  lcm_t* lcm = lcm_create(nullptr);
  if (lcm == nullptr) {
    std::printf("FAILED: lcm_create (udpm needs a multicast route)\n");
    return 1;
  }
  // LCM queues 30 messages per subscription by default and drops the rest: a burst's answers
  // arrive while we are still sending.
  lcm_subscription_set_queue_capacity(lcm_subscribe(lcm, "GNEP_STATUS", &on_status, nullptr), 100000);
  lcm_subscription_set_queue_capacity(lcm_subscribe(lcm, "GNEP_TRAJECTORY", &on_trajectory, nullptr), 100000);
  Client c{lcm};
  // Warm-up: the daemon answers (a first list also builds its caches).
  c.nominal(0.5);
  std::vector<std::pair<std::int64_t, std::int64_t>> bursts_seq;  // first, last seq of each burst
  std::vector<std::int64_t> after_burst;                          // first nominal seq after each

  if (mode == "overload") {
    for (int b = 0; b < bursts; ++b) {
      c.nominal(1.0);
      const std::int64_t first = c.live_seq;
      for (int i = 0; i < 1000; ++i) c.live();
      bursts_seq.emplace_back(first, c.live_seq - 1);
      c.pump(10.0);
      after_burst.push_back(c.live_seq);
      c.nominal(1.0);
    }
  } else if (mode == "stall") {
    c.nominal(seconds);
  } else if (mode == "clock") {
    c.nominal(1.0);
    c.nominal(1.0, 100.0, [&](int) { c.live(-5'000'000, 1); });
    c.nominal(2.0);
    c.nominal(1.0, 100.0, [&](int) { c.live(+5'000'000, 2); });
    c.nominal(1.0);
  } else {  // two-publishers
    std::int64_t stray = 1;
    c.nominal(1.0);
    c.nominal(2.0, 100.0, [&](int i) {  // a replay of a recording 10 s old, at 20 Hz
      c.live();
      if (i % 5 == 0) c.send(stray++, wall_utime() - 10'000'000, 3);
    });
    c.nominal(1.0);
    c.nominal(2.0, 100.0, [&](int i) {  // a second live sender with its own (lower) seq counter
      c.live();
      if (i % 5 == 2) c.send(stray++, wall_utime(), 4);
    });
    c.nominal(1.0);
  }
  c.pump(1500.0);  // the last answers

  // --- Every list one status; the order and age of plans.
  // A stop (SIGSTOP) that lands after the daemon's last age check and before its send delivers a
  // plan judged fresh late; no process can prevent that, and the trajectory's source_utime is what
  // its receiver judges. Told apart by the daemon's own cycle time at its decision (cycle_ms,
  // taken at the check): counted, printed, at most one per stall; any other stale plan fails.
  int missing = 0, duplicate = 0, superseded = 0, stale_plans = 0, late_unsaid = 0, deadline_missed = 0;
  int stopped_after_check = 0;
  std::map<int, int> codes;
  for (const auto& [seq, s] : g_sent) {
    missing += s.statuses == 0;
    duplicate += s.statuses > 1;
    if (s.statuses == 0) continue;
    codes[s.status.code]++;
    superseded += s.status.code == S::ERR_OVERLOAD;
    if (s.status.trajectory_type == T::TYPE_NORMAL) {
      const double age_ms = static_cast<double>(s.status.utime - s.status.source_utime) * 1e-3 - s.status.solve_ms;
      if (age_ms > stale_ms + 20.0) {
        const bool after_check = s.status.cycle_ms <= stale_ms;
        (after_check ? stopped_after_check : stale_plans)++;
        std::printf("%s: seq %lld planned at age %.1f ms, decided at %.1f ms (%s)\n",
                    after_check ? "stopped between the daemon's age check and its send" : "stale plan",
                    static_cast<long long>(seq), age_ms, s.status.cycle_ms, s.status.message.c_str());
      }
      deadline_missed += s.status.code == S::DEADLINE_MISSED;
      late_unsaid += s.status.cycle_ms > deadline_ms && s.status.code != S::DEADLINE_MISSED;
    }
  }
  std::int64_t last = 0;
  int out_of_order = 0;
  for (const Received& r : g_log)
    if (!r.is_status && r.trajectory.source_seq > 0) {
      out_of_order += r.trajectory.source_seq < last;
      last = std::max(last, r.trajectory.source_seq);
    }
  std::printf("%s: %zu lists sent; missing status %d, duplicate %d, superseded %d, deadline missed %d, "
              "NORMAL plans from stale lists %d, plans out of order %d, late plans not saying so %d\nstatus codes:",
              mode.c_str(), g_sent.size(), missing, duplicate, superseded, deadline_missed, stale_plans, out_of_order,
              late_unsaid);
  for (const auto& [code, n] : codes) std::printf(" %dx%d", code, n);
  std::printf("\n");
  expect(missing == 0, "every list gets a status");
  expect(duplicate == 0, "no list gets two statuses");
  expect(stale_plans == 0, "no NORMAL plan from a list older than --stale-ms");
  expect(stopped_after_check <= (mode == "stall" ? gaps : 0), "at most one plan per stall stopped after its check");
  expect(out_of_order == 0, "never a plan of an older list after a newer one");
  expect(late_unsaid == 0, "a plan published after its deadline says DEADLINE_MISSED");

  std::vector<double> nominal_latency;
  for (const auto& [seq, s] : g_sent)
    if (s.latency_ms >= 0.0) nominal_latency.push_back(s.latency_ms);

  if (mode == "overload") {
    std::printf("latency of planned lists ms: p50 %.2f p99 %.2f max %.2f over %zu\n", percentile(nominal_latency, 50),
                percentile(nominal_latency, 99), percentile(nominal_latency, 100), nominal_latency.size());
    for (std::size_t b = 0; b < bursts_seq.size(); ++b) {
      int planned = 0;
      for (std::int64_t q = bursts_seq[b].first; q <= bursts_seq[b].second; ++q) planned += g_sent[q].trajectories > 0;
      // Back to nominal within one cycle: of the first two lists after the burst (10 ms apart),
      // one is planned on by itself.
      const Sent& a = g_sent[after_burst[b]];
      const Sent& a2 = g_sent[after_burst[b] + 1];
      const Sent& back = a.latency_ms >= 0.0 ? a : a2;
      std::printf("burst %zu: 1000 lists, %d planned on, %d superseded; first list after it: code %d, latency "
                  "%.2f ms; second: code %d, latency %.2f ms\n",
                  b + 1, planned, 1000 - planned, a.status.code, a.latency_ms, a2.status.code, a2.latency_ms);
      expect(planned >= 1 && planned < 1000, "a burst is planned on, not queued");
      expect(back.latency_ms >= 0.0, "one of the first two lists after a burst gets its own plan");
      if (timing)
        expect(back.latency_ms >= 0.0 && back.status.code != S::DEADLINE_MISSED && back.status.cycle_ms <= deadline_ms,
               "the first plan after a burst is within its deadline");
    }
  } else if (mode == "stall") {
    // Silences: gaps between statuses; what came first after each.
    Clock::time_point last_send{};
    for (const auto& [seq, s] : g_sent) last_send = std::max(last_send, s.at);
    int found = 0;
    for (std::size_t i = 1; i < g_log.size(); ++i) {
      std::size_t prev = i;
      while (prev > 0 && !g_log[prev - 1].is_status) --prev;
      if (!g_log[i].is_status || prev == 0) continue;
      const double gap = std::chrono::duration<double, std::milli>(g_log[i].at - g_log[prev - 1].at).count();
      // Longer than the daemon's watchdog period (a live daemon speaks at least that often), while
      // lists were still being sent.
      if (gap < 400.0 || g_log[prev - 1].at > last_send) continue;
      ++found;
      // The first trajectory after the silence.
      const Received* first = nullptr;
      for (std::size_t k = prev; k < g_log.size() && first == nullptr; ++k)
        if (!g_log[k].is_status) first = &g_log[k];
      // Its status (the first status after the silence with the same trajectory type).
      std::string why;
      for (std::size_t k = i; k < g_log.size(); ++k)
        if (g_log[k].is_status && first != nullptr && g_log[k].status.trajectory_type == first->trajectory.type) {
          why = std::to_string(g_log[k].status.code) + " " + g_log[k].status.message;
          break;
        }
      expect(first != nullptr, "a trajectory after the stall");
      if (first == nullptr) continue;
      std::printf("silence of %.0f ms; first trajectory after it: type %d source_seq %lld (status %s)\n", gap,
                  first->trajectory.type, static_cast<long long>(first->trajectory.source_seq), why.c_str());
      if (first->trajectory.type == T::TYPE_NORMAL) {
        const Sent& s = g_sent[first->trajectory.source_seq];
        const double age = std::chrono::duration<double, std::milli>(first->at - s.at).count();
        // Fresh, or decided fresh before the stop landed (above: stopped between check and send).
        expect(age <= stale_ms + deadline_ms + 50.0 || (s.statuses > 0 && s.status.cycle_ms <= stale_ms),
               "the first plan after a stall is for a fresh list");
      } else {
        expect(!why.empty(), "a FALLBACK after a stall comes with its reason");
      }
    }
    std::printf("silences found %d (expected %d)\n", found, gaps);
    expect(found == gaps, "each stall is seen as one silence");
  } else if (mode == "clock") {
    int shifted_planned = 0, back_stale = 0, fwd_future = 0, back = 0, fwd = 0, planned_after = 0;
    for (const auto& [seq, s] : g_sent) {
      if (s.kind == 1) { ++back; back_stale += s.status.code == S::ERR_STALE; }
      if (s.kind == 2) { ++fwd; fwd_future += s.status.code == S::ERR_FUTURE; }
      if (s.kind != 0 && s.trajectories > 0 && s.status.trajectory_type == T::TYPE_NORMAL) ++shifted_planned;
    }
    for (auto it = g_sent.rbegin(); it != g_sent.rend() && it->second.kind == 0; ++it) planned_after += it->second.latency_ms >= 0.0;
    int fallbacks = 0;
    for (const Received& r : g_log) fallbacks += !r.is_status && r.trajectory.type == T::TYPE_FALLBACK;
    std::printf("utime -5 s: %d of %d ERR_STALE; +5 s: %d of %d ERR_FUTURE; planned on: %d; FALLBACKs %d; "
                "planned in the last second: %d\n", back_stale, back, fwd_future, fwd, shifted_planned, fallbacks,
                planned_after);
    expect(back_stale == back && fwd_future == fwd, "shifted utimes are refused with their code");
    expect(shifted_planned == 0, "no plan from a list with a shifted utime");
    expect(fallbacks >= 2, "the watchdog's FALLBACK while only shifted lists come");
    expect(planned_after > 50, "planned on again once the clock is back");
  } else {
    int stray = 0, stray_planned = 0, flagged = 0, live = 0, live_answered = 0;
    for (const auto& [seq, s] : g_sent) {
      if (s.kind >= 3) {
        ++stray;
        flagged += s.status.code == S::ERR_SECOND_PUBLISHER;
        stray_planned += s.trajectories > 0;
      } else {
        ++live;
        live_answered += s.statuses == 1 && (s.trajectories == 1 || s.status.code == S::ERR_OVERLOAD);
      }
    }
    std::printf("stray lists %d: ERR_SECOND_PUBLISHER %d, with a trajectory %d; live lists %d, answered by a plan or "
                "as superseded %d\n", stray, flagged, stray_planned, live, live_answered);
    expect(stray_planned == 0, "no trajectory for a stray list");
    expect(flagged >= stray - 4, "the stray stream is reported as ERR_SECOND_PUBLISHER (after 2 lists of each)");
    expect(live_answered == live, "the live stream is still answered");
  }
  lcm_destroy(lcm);
  std::printf(g_failures == 0 ? "PASSED\n" : "%d checks FAILED\n", g_failures);
  return g_failures == 0 ? 0 : 1;
}
