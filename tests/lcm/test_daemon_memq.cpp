// The daemon in-process on memq://: its LCM thread and planner thread, answers to valid lists,
// every bad input's status, fallback and ESTOP trajectories, the watchdog, and a clean stop.
#include "daemon.hpp"
#include "lcm_test_support.hpp"

#include <gnep_lcm/trajectory_t.hpp>

#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <functional>
#include <mutex>
#include <thread>

using namespace gnep;
using namespace gnep::lcmd;
using namespace gnep::lcmd::test;
using S = gnep_lcm::planner_status_t;
using T = gnep_lcm::trajectory_t;

namespace {

struct Answers {
  std::mutex mutex;
  std::vector<T> trajectories, predictions;
  std::vector<S> statuses;
};

template <class Msg>
void collect(const lcm_recv_buf_t* rbuf, std::vector<Msg>& into, std::mutex& m) {
  Msg msg;
  REQUIRE(msg.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) == static_cast<int>(rbuf->data_size));
  std::lock_guard<std::mutex> lock(m);
  into.push_back(msg);
}

// A daemon on its own memq:// provider, running on a thread for the test's lifetime.
class RunningDaemon {
 public:
  explicit RunningDaemon(DaemonConfig config) {
    lcm_ = lcm_create("memq://");
    REQUIRE(lcm_ != nullptr);
    std::string error;
    daemon_ = Daemon::create(config, &error, lcm_);
    INFO(error);
    REQUIRE(daemon_);
    lcm_subscribe(lcm_, "GNEP_TRAJECTORY", &on<T, &Answers::trajectories>, &answers);
    lcm_subscribe(lcm_, "GNEP_PREDICTION", &on<T, &Answers::predictions>, &answers);
    lcm_subscribe(lcm_, "GNEP_STATUS", &on<S, &Answers::statuses>, &answers);
    thread_ = std::thread([this] { daemon_->run(stop_); });
  }
  ~RunningDaemon() {
    stop_ = true;
    thread_.join();  // run() returns: a clean stop
    daemon_.reset();
    lcm_destroy(lcm_);
  }
  void send(const std::vector<std::uint8_t>& bytes) {
    REQUIRE(lcm_publish(lcm_, "GNEP_OBJECT_LIST", bytes.data(), static_cast<unsigned>(bytes.size())) == 0);
  }
  // Waits (up to 10 s) until `done` holds over the answers.
  bool wait(const std::function<bool(Answers&)>& done) {
    for (int i = 0; i < 1000; ++i) {
      {
        std::lock_guard<std::mutex> lock(answers.mutex);
        if (done(answers)) return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }
  std::size_t statuses() {
    std::lock_guard<std::mutex> lock(answers.mutex);
    return answers.statuses.size();
  }
  Daemon& daemon() { return *daemon_; }
  Answers answers;

 private:
  template <class Msg, std::vector<Msg> Answers::*member>
  static void on(const lcm_recv_buf_t* rbuf, const char*, void* user) {
    auto* a = static_cast<Answers*>(user);
    collect(rbuf, a->*member, a->mutex);
  }
  lcm_t* lcm_ = nullptr;
  std::unique_ptr<Daemon> daemon_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace

TEST_CASE("memq: a valid list gets one trajectory, one prediction and one status", "[lcm][daemon]") {
  DaemonConfig config;
  config.deadline_ms = 2000.0;  // plan quality must not depend on the machine's speed (sanitizers)
  RunningDaemon d{config};
  const auto list = paper_list(1, kNow);
  const std::int64_t now = list.utime;
  d.send(encode(list));
  REQUIRE(d.wait([](Answers& a) { return !a.statuses.empty() && !a.trajectories.empty(); }));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::lock_guard<std::mutex> lock(d.answers.mutex);
  REQUIRE(d.answers.statuses.size() == 1);
  REQUIRE(d.answers.trajectories.size() == 1);
  const S& st = d.answers.statuses[0];
  INFO(st.message);
  CHECK(st.source_seq == 1);
  CHECK(st.source_utime == now);
  CHECK(st.code < 100);
  const T& t = d.answers.trajectories[0];
  CHECK(t.source_seq == 1);
  CHECK(t.type == T::TYPE_NORMAL);
  CHECK(t.num_points > 10);
  CHECK(t.object_id == 1);
  if (st.code != S::OK_EGO_ALONE) {
    REQUIRE(d.answers.predictions.size() == 1);
    CHECK(d.answers.predictions[0].object_id == 2);
    CHECK(st.opponent_id == 2);
  }
}

TEST_CASE("memq: every matched road user gets a prediction, the game's opponent first", "[lcm][daemon]") {
  DaemonConfig config;
  config.deadline_ms = 2000.0;
  RunningDaemon d{config};
  static const Intersection map = Intersection::create(IntersectionSpec{}).value();
  auto list = paper_list(1, kNow, 28.0, 7.0, 10.0, 7.5, true);  // id 2: the paper's opponent, upstream
  list.objects.push_back(car_on_route(map, Route{kArmNorthWest, Manoeuvre::kStraight}, 7, 40.0, 8.0));
  list.objects.push_back(make_car(5, 300.0, -300.0, 0.0, 5.0));  // off every road: no prediction
  list.num_objects = 3;
  d.send(encode(list));
  REQUIRE(d.wait([](Answers& a) { return !a.statuses.empty() && a.predictions.size() >= 2; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::lock_guard<std::mutex> lock(d.answers.mutex);
  REQUIRE(d.answers.statuses.size() == 1);
  const S& st = d.answers.statuses[0];
  INFO(st.message);
  CHECK(st.num_conflicting == 2);
  REQUIRE(d.answers.predictions.size() == 2);
  CHECK(d.answers.predictions[0].object_id == st.opponent_id);
  CHECK(d.answers.predictions[0].object_id != d.answers.predictions[1].object_id);
  for (const T& p : d.answers.predictions) {
    CHECK(p.source_seq == 1);
    CHECK(p.type == T::TYPE_NORMAL);
    REQUIRE(p.num_points > 10);
    const auto& o = p.object_id == 2 ? list.objects[0] : list.objects[1];
    CHECK((p.object_id == 2 || p.object_id == 7));
    CHECK(std::hypot(p.points[0].x - o.x, p.points[0].y - o.y) < 0.05);  // starts where the object is
    for (int q = 1; q < p.num_points; ++q) CHECK(p.points[static_cast<std::size_t>(q)].t > p.points[static_cast<std::size_t>(q - 1)].t);
  }
  CHECK(d.answers.predictions[1].seq == d.answers.predictions[0].seq + 1);
}

TEST_CASE("memq: bad input before any valid list gets its code and an ESTOP", "[lcm][daemon]") {
  RunningDaemon d{DaemonConfig{}};
  auto bad = bad_inputs(1, kNow, 0);
  d.send(bad[0].bytes);  // truncated
  REQUIRE(d.wait([](Answers& a) { return !a.statuses.empty() && !a.trajectories.empty(); }));
  std::lock_guard<std::mutex> lock(d.answers.mutex);
  CHECK(d.answers.statuses[0].code == S::ERR_TRUNCATED);
  CHECK(d.answers.statuses[0].trajectory_type == T::TYPE_ESTOP);
  CHECK(d.answers.trajectories[0].type == T::TYPE_ESTOP);
  CHECK(d.answers.trajectories[0].num_points == 0);
}

TEST_CASE("memq: every bad input gets its own status, valid lists are answered afterwards", "[lcm][daemon]") {
  DaemonConfig config;
  config.plan_hold_ms = 1e7;  // the last plan stands: refused inputs get a status only
  config.deadline_ms = 2000.0;
  RunningDaemon d{config};
  std::int64_t seq = 1, last_accepted = 0;
  const std::size_t n_bad = bad_inputs(1, kNow, 0).size();
  for (std::size_t i = 0; i < n_bad; ++i) {
    // A valid list, then the bad input built around the next seq (fresh utime).
    const std::size_t before = d.statuses() + 1;
    d.send(encode(paper_list(seq, kNow)));
    last_accepted = seq++;
    REQUIRE(d.wait([&](Answers& a) { return a.statuses.size() >= before; }));
    const BadInput bad = bad_inputs(seq, kNow, last_accepted)[i];
    if (!bad.needs_gate_state) ++seq;
    if (bad.code == S::ERR_EGO_OFF_MAP) last_accepted = seq - 1;
    d.send(bad.bytes);
    REQUIRE(d.wait([&](Answers& a) { return a.statuses.size() >= before + 1; }));
    std::lock_guard<std::mutex> lock(d.answers.mutex);
    INFO(bad.name << ": " << d.answers.statuses.back().message);
    CHECK(d.answers.statuses.back().code == bad.code);
    // The off-map ego carries a fresh state: answered by a FALLBACK stop; others: the plan stands.
    CHECK(d.answers.statuses.back().trajectory_type ==
          (bad.code == S::ERR_EGO_OFF_MAP ? T::TYPE_FALLBACK : std::int8_t{-1}));
  }
  d.send(encode(paper_list(seq, kNow)));
  REQUIRE(d.wait([&](Answers& a) { return !a.statuses.empty() && a.statuses.back().source_seq == seq; }));
  std::lock_guard<std::mutex> lock(d.answers.mutex);
  CHECK(d.answers.statuses.back().code < 100);
  CHECK(d.answers.trajectories.back().source_seq == seq);
  CHECK(d.answers.trajectories.back().type == T::TYPE_NORMAL);
}

TEST_CASE("memq: without a recent plan a refused input gets a FALLBACK from the last ego state", "[lcm][daemon]") {
  DaemonConfig config;
  config.plan_hold_ms = 0.0;
  config.deadline_ms = 2000.0;
  RunningDaemon d{config};
  const auto valid = paper_list(1, kNow);
  d.send(encode(valid));
  REQUIRE(d.wait([](Answers& a) { return a.statuses.size() == 1; }));
  auto nan = paper_list(2, kNow);
  nan.objects[0].x = std::numeric_limits<double>::quiet_NaN();
  d.send(encode(nan));
  REQUIRE(d.wait([](Answers& a) { return a.statuses.size() == 2 && a.trajectories.size() == 2; }));
  std::lock_guard<std::mutex> lock(d.answers.mutex);
  CHECK(d.answers.statuses[1].code == S::ERR_NON_FINITE);
  CHECK(d.answers.statuses[1].source_seq == 2);
  const T& fb = d.answers.trajectories[1];
  CHECK(fb.type == T::TYPE_FALLBACK);
  CHECK(fb.source_seq == -1);                  // not planned from list 2
  CHECK(fb.source_utime == valid.utime);       // t = 0 at the last known ego state
  REQUIRE(fb.num_points > 2);
  CHECK(fb.points[0].x == Approx(valid.ego.x).margin(0.05));
  CHECK(fb.points[0].v == Approx(valid.ego.v));
  CHECK(fb.points.back().v == 0.0);
}

TEST_CASE("memq: the watchdog publishes the fallback when valid lists stop", "[lcm][daemon]") {
  DaemonConfig config;
  config.watchdog_ms = 100.0;
  RunningDaemon d{config};
  d.send(encode(paper_list(1, kNow)));
  REQUIRE(d.wait([](Answers& a) {
    for (const S& s : a.statuses)
      if (s.code == S::ERR_WATCHDOG) return true;
    return false;
  }));
  std::lock_guard<std::mutex> lock(d.answers.mutex);
  const S& w = d.answers.statuses.back();
  CHECK(w.code == S::ERR_WATCHDOG);
  CHECK(w.source_seq == -1);
  CHECK(w.trajectory_type == T::TYPE_FALLBACK);
  CHECK(d.answers.trajectories.back().type == T::TYPE_FALLBACK);
  CHECK(d.answers.trajectories.back().source_seq == -1);
  CHECK(d.daemon().counters().watchdog >= 1);
}

TEST_CASE("memq: with a 1 ms deadline every list is still answered, by a plan or a fallback", "[lcm][daemon]") {
  DaemonConfig config;
  config.deadline_ms = 1.0;
  RunningDaemon d{config};
  for (int i = 1; i <= 10; ++i) {
    const std::size_t before = d.statuses();
    d.send(encode(paper_list(i, kNow, 20.0 + 0.3 * i, 7.0, 25.0 + 0.3 * i, 7.5)));
    REQUIRE(d.wait([&](Answers& a) { return a.statuses.size() > before && a.trajectories.size() >= a.statuses.size(); }));
  }
  std::lock_guard<std::mutex> lock(d.answers.mutex);
  REQUIRE(d.answers.statuses.size() == 10);
  for (std::size_t i = 0; i < 10; ++i) {
    const S& s = d.answers.statuses[i];
    INFO(s.message);
    CHECK(s.source_seq == static_cast<std::int64_t>(i + 1));
    CHECK((s.code == S::OK || s.code == S::OK_APPROXIMATE || s.code == S::DEADLINE_MISSED || s.code == S::ERR_PLANNER));
    CHECK(d.answers.trajectories[i].source_seq == s.source_seq);
    // A plan (OK, OK_APPROXIMATE) is NORMAL; a deadline without a profile is the planner's
    // minimum-risk manoeuvre (FALLBACK), and the status says which was published.
    CHECK(d.answers.trajectories[i].type == s.trajectory_type);
    if (s.code == S::OK || s.code == S::OK_APPROXIMATE) CHECK(s.trajectory_type == T::TYPE_NORMAL);
    if (s.code == S::ERR_PLANNER) CHECK(s.trajectory_type == T::TYPE_FALLBACK);
  }
}

TEST_CASE("memq: a burst faster than the planner: planned on the newest, every list one status, plans in order",
          "[lcm][daemon]") {
  DaemonConfig config;
  config.deadline_ms = 200.0;
  config.gate.stale_age_ms = 5000.0;  // slow sanitizer builds: no list may age out here
  RunningDaemon d{config};
  const int n = 300;
  std::vector<std::vector<std::uint8_t>> lists;
  for (int i = 1; i <= n; ++i) lists.push_back(encode(paper_list(i, kNow, 20.0 + 0.02 * i, 7.0, 25.0 + 0.02 * i, 7.5)));
  for (const auto& b : lists) d.send(b);
  REQUIRE(d.wait([&](Answers& a) { return a.statuses.size() >= static_cast<std::size_t>(n); }));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::lock_guard<std::mutex> lock(d.answers.mutex);
  std::vector<int> per_seq(n + 1, 0);
  int superseded = 0;
  for (const S& s : d.answers.statuses) {
    REQUIRE(s.source_seq >= 1);
    REQUIRE(s.source_seq <= n);
    per_seq[static_cast<std::size_t>(s.source_seq)]++;
    if (s.code == S::ERR_OVERLOAD) {
      ++superseded;
      CHECK(s.trajectory_type == -1);
    }
  }
  for (int i = 1; i <= n; ++i) CHECK(per_seq[static_cast<std::size_t>(i)] == 1);
  std::int64_t last = 0;
  for (const T& t : d.answers.trajectories) {
    CHECK(t.source_seq > last);  // never a plan of an older list after a newer one
    last = t.source_seq;
  }
  CHECK(last == n);  // the newest list is planned on
  CHECK(superseded > 0);
  CHECK(superseded == d.daemon().counters().superseded);
  CHECK(static_cast<std::size_t>(superseded) + d.answers.trajectories.size() == static_cast<std::size_t>(n));
}
