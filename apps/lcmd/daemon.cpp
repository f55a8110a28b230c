#include "daemon.hpp"

#include <gnep_lcm/planner_status_t.hpp>
#include <gnep_lcm/trajectory_t.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>
#include <utility>
#include <thread>

namespace gnep::lcmd {

using Status = gnep_lcm::planner_status_t;
using Traj = gnep_lcm::trajectory_t;

class Daemon::LcmSink final : public PublishSink {
 public:
  explicit LcmSink(lcm_t* lcm) : lcm_(lcm) {}
  int publish(const char* channel, const void* data, int size) noexcept override {
    return lcm_publish(lcm_, channel, data, static_cast<unsigned int>(size));
  }

 private:
  lcm_t* lcm_;
};

namespace {

constexpr int kNotesPerRound = 16;  // statuses of notes published between checks for a new list

double ms_between(MonoClock::time_point a, MonoClock::time_point b) noexcept {
  return std::chrono::duration<double, std::milli>(b - a).count();
}
MonoClock::duration ms(double value) {
  return std::chrono::duration_cast<MonoClock::duration>(std::chrono::duration<double, std::milli>(value));
}

void on_object_list(const lcm_recv_buf_t* rbuf, const char* /*channel*/, void* user) {
  auto* daemon = static_cast<Daemon*>(user);
  const int size = rbuf->data_size > 0x7fffffffu ? 0x7fffffff : static_cast<int>(rbuf->data_size);
  daemon->on_object_list_bytes(rbuf->data, size);
}

}  // namespace

std::unique_ptr<Daemon> Daemon::create(const DaemonConfig& config, std::string* error, lcm_t* lcm) {
  auto fail = [&](const std::string& why) -> std::unique_ptr<Daemon> {
    if (error != nullptr) *error = why;
    return nullptr;
  };
  std::unique_ptr<Daemon> d(new Daemon());
  d->config_ = config;
  std::string why;
  d->planner_ = Planner::create(daemon_planner_options(config), &why);
  if (!d->planner_) return fail(why);
  if (lcm != nullptr) {
    d->lcm_ = lcm;
  } else {
    d->lcm_ = lcm_create(config.lcm_url.empty() ? nullptr : config.lcm_url.c_str());
    if (d->lcm_ == nullptr) return fail("lcm_create failed for URL '" + config.lcm_url + "' (udpm needs a multicast route)");
    d->owns_lcm_ = true;
  }
  d->sink_ = std::make_unique<LcmSink>(d->lcm_);
  d->publisher_ = std::make_unique<Publisher>(*d->sink_, config.trajectory_channel, config.prediction_channel,
                                              config.status_channel);
  d->queue_ = std::make_unique<HandoffQueue>(config.queue_slots);
  d->notes_.resize(d->queue_->note_capacity());
  d->decode_ = std::make_unique<DecodeWorkspace>(config.caps);
  d->gate_ = std::make_unique<InputGate>(config.gate);
  d->staging_ = std::make_unique<InputSnapshot>();
  d->current_ = std::make_unique<InputSnapshot>();
  d->outcome_ = std::make_unique<PlanOutcome>();
  d->fallback_ = std::make_unique<PlanTrajectory>();
  d->prediction_ = std::make_unique<PlanTrajectory>();
  d->subscription_ = lcm_subscribe(d->lcm_, config.object_list_channel.c_str(), &on_object_list, d.get());
  if (d->subscription_ == nullptr) return fail("lcm_subscribe failed");
  lcm_subscription_set_queue_capacity(d->subscription_, 1024);  // LCM's own queue: bursts
  return d;
}

Daemon::~Daemon() {
  if (lcm_ != nullptr && subscription_ != nullptr) lcm_unsubscribe(lcm_, subscription_);
  if (owns_lcm_ && lcm_ != nullptr) lcm_destroy(lcm_);
}

void Daemon::on_object_list_bytes(const void* data, int size) noexcept {
  received_.fetch_add(1, std::memory_order_relaxed);
  InputSnapshot& s = *staging_;
  decode_and_check(data, size, *decode_, s);
  s.received = MonoClock::now();
  s.age_ms = 0.0;
  gate_->check(s, wall_utime());
  if (s.code == Status::ERR_SECOND_PUBLISHER) second_publisher_.fetch_add(1, std::memory_order_relaxed);
  queue_->push(s, s.code == Status::OK);
}

void Daemon::run(const std::atomic<bool>& stop) {
  std::thread planner([this, &stop] { planner_loop(stop); });
  while (!stop.load(std::memory_order_relaxed)) {
    if (lcm_handle_timeout(lcm_, 50) < 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  queue_->stop();
  planner.join();
}

void Daemon::count(std::int16_t code) noexcept {
  if (code >= 0 && code < static_cast<std::int16_t>(by_code_.size())) by_code_[static_cast<std::size_t>(code)]++;
}

void Daemon::remember_ego(const InputSnapshot& in, bool matched, double s, double d) noexcept {
  have_ego_ = true;
  ego_ = EgoKinematics{in.ego.x, in.ego.y, in.ego.yaw, in.ego.v, in.ego.a};
  ego_matched_ = matched;
  ego_s_ = s;
  ego_d_ = d;
  ego_utime_ = in.utime;
  ego_seq_ = in.seq;
  ego_id_ = in.ego.id;
}

// Status for a refused input; a FALLBACK stop when no NORMAL plan is recent enough (or forced).
void Daemon::refuse(const InputNote& in, std::int16_t code, const char* why, bool force_fallback) noexcept {
  const MonoClock::time_point now = MonoClock::now();
  const bool plan_stands = !force_fallback && have_plan_ && ms_between(plan_time_, now) <= config_.plan_hold_ms;
  StatusFields st;
  st.source_seq = in.seq;
  st.source_utime = in.utime;
  st.code = code;
  st.num_objects = in.num_objects;
  if (!plan_stands) {
    PlanTrajectory& fb = *fallback_;
    if (have_ego_) {
      make_stop_trajectory(ego_, ego_matched_ ? &planner_->ego_path() : nullptr, ego_s_, ego_d_, config_.stop, fb);
      fb.type = Traj::TYPE_FALLBACK;
      fb.source_utime = ego_utime_;  // t = 0 at the ego state it starts from
      // It answers the list it was planned from only when that list is the one refused now.
      fb.source_seq = in.seq == ego_seq_ ? ego_seq_ : -1;
      fb.object_id = ego_id_;
    } else {  // nothing known about the ego: stop now, no points
      fb.type = Traj::TYPE_ESTOP;
      fb.num_points = 0;
      fb.source_utime = in.utime;
      fb.source_seq = in.seq;
      fb.object_id = 0;
    }
    publisher_->publish_trajectory(fb);
    st.trajectory_type = fb.type;
    fallbacks_++;
    have_plan_ = false;  // the fallback replaces the last plan
  }
  std::snprintf(text_.data(), text_.size(), "%s%s", why, plan_stands ? " (last plan stands)" : "");
  st.message = text_.data();
  st.cycle_ms = ms_between(in.received, MonoClock::now());
  publisher_->publish_status(st);
  count(code);
  if (config_.verbose)
    std::fprintf(stderr, "gnep-lcmd: seq %lld: code %d: %s\n", static_cast<long long>(in.seq), code, text_.data());
}

// A valid list replaced by a newer one before the planner took it: its status, no trajectory
// (the plan of the newer list, published before, is the answer to follow).
void Daemon::report_superseded(const InputNote& in) noexcept {
  StatusFields st;
  st.source_seq = in.seq;
  st.source_utime = in.utime;
  st.code = Status::ERR_OVERLOAD;
  st.message = "superseded: a newer list arrived before the planner was free (planned on the newest)";
  st.num_objects = in.num_objects;
  st.cycle_ms = ms_between(in.received, MonoClock::now());
  publisher_->publish_status(st);
  count(Status::ERR_OVERLOAD);
  superseded_++;
}

void Daemon::handle(const InputSnapshot& in) noexcept {
  if (in.code != Status::OK) return refuse(note_of(in, false), in.code, in.detail, false);
  // Judged again when the planner takes it: its age at reception plus its wait here (our
  // monotonic clock), so that nothing that waited through a stall is planned on as fresh.
  const double age_now_ms = in.age_ms + ms_between(in.received, MonoClock::now());
  if (age_now_ms > config_.gate.stale_age_ms) {
    stale_at_take_++;
    std::snprintf(note_text_.data(), note_text_.size(),
                  "older than --stale-ms when the planner took it (%.0f ms): not planned on", age_now_ms);
    return refuse(note_of(in, false), Status::ERR_STALE, note_text_.data(), false);
  }
  PlanOutcome& out = *outcome_;
  const MonoClock::time_point deadline = in.received + ms(config_.deadline_ms);
  planner_->plan(in, deadline, out);
  last_valid_ = MonoClock::now();  // a fresh, checked list: the watchdog is satisfied
  armed_ = true;
  if (!out.has_ego_plan) {
    // A finite ego state that cannot be planned from still is the latest known one.
    // A list with a fresh ego state is always answered by a trajectory: the stop from that state.
    remember_ego(in, out.ego_matched, out.ego_s, out.ego_d);
    return refuse(note_of(in, false), out.code, out.message.data(), true);
  }
  remember_ego(in, true, out.ego_s, out.ego_d);
  const MonoClock::time_point now = MonoClock::now();
  const bool late = now > deadline;
  // A plan ready only after its list went stale (the process stopped mid-solve, or overran) starts
  // from a state too old to follow: not published.
  const double age_ready_ms = in.age_ms + ms_between(in.received, now);
  if (age_ready_ms > config_.gate.stale_age_ms) {
    stale_at_take_++;
    std::snprintf(note_text_.data(), note_text_.size(),
                  "older than --stale-ms when its plan was ready (%.0f ms): plan not published", age_ready_ms);
    return refuse(note_of(in, false), Status::ERR_STALE, note_text_.data(), false);
  }
  publisher_->publish_trajectory(out.ego_plan);
  // Every matched road user's prediction, the game opponent's first (one message each).
  for (int q = 0; q < out.num_predictions; ++q) {
    planner_->prediction(q, in, *prediction_);
    publisher_->publish_prediction(*prediction_);
  }
  StatusFields st;
  st.source_seq = in.seq;
  st.source_utime = in.utime;
  st.code = late ? Status::DEADLINE_MISSED : out.code;  // a plan published late says so in its code
  if (late) {
    std::snprintf(text_.data(), text_.size(), "%s (published %.1f ms after the deadline)", out.message.data(),
                  ms_between(deadline, now));
    st.message = text_.data();
    late_++;
  } else {
    st.message = out.message.data();
  }
  st.trajectory_type = out.ego_plan.type;  // NORMAL, or FALLBACK: the planner's minimum-risk manoeuvre
  st.solve_ms = out.solve_ms;
  st.cycle_ms = ms_between(in.received, now);  // the instant judged against the deadline above
  st.j_exact = out.j_exact;
  st.evaluations = out.evaluations;
  st.opponent_id = out.opponent_id;
  st.num_objects = in.num_objects;
  st.num_conflicting = out.num_conflicting;
  publisher_->publish_status(st);
  count(st.code);
  if (out.ego_plan.type == Traj::TYPE_NORMAL) {
    planned_++;
    have_plan_ = true;
    plan_time_ = now;
  } else {
    fallbacks_++;
    have_plan_ = false;  // the fallback replaces the last plan
  }
}

// The planner thread's own liveness (a gap between its wake-ups: SIGSTOP, a starved or paused
// process), then the watchdog.
void Daemon::watch(MonoClock::time_point now) noexcept {
  const double gap_ms = ms_between(last_wake_, now);
  last_wake_ = now;
  if (gap_ms > stall_ms_) {
    stalled_ = true;
    last_stall_ = now;
    last_stall_ms_ = gap_ms;
    stalls_++;
    if (gap_ms > longest_stall_ms_.load()) longest_stall_ms_.store(gap_ms);
  }
  if (armed_ && ms_between(last_valid_, now) > config_.watchdog_ms &&
      (watchdog_.load() == 0 || ms_between(last_watchdog_, now) >= config_.watchdog_ms)) {
    InputNote marker;
    marker.received = now;  // answers no list: source_seq -1
    const bool recent_stall = stalled_ && ms_between(last_stall_, now) <= config_.watchdog_ms;
    if (recent_stall)
      std::snprintf(note_text_.data(), note_text_.size(),
                    "no valid object list within --watchdog-ms (the daemon itself did not run for %.0f ms)",
                    last_stall_ms_);
    refuse(marker, Status::ERR_WATCHDOG,
           recent_stall ? note_text_.data() : "no valid object list within --watchdog-ms", true);
    last_watchdog_ = now;
    watchdog_++;
  }
}

void Daemon::planner_loop(const std::atomic<bool>& stop) noexcept {
  const MonoClock::duration tick = ms(std::min(50.0, config_.watchdog_ms / 4.0));
  // Longer than any wake-up gap of a running planner thread (a tick, or a solve to its deadline).
  stall_ms_ = std::max(config_.gate.stale_age_ms, 2.0 * (std::min(50.0, config_.watchdog_ms / 4.0) + config_.deadline_ms));
  last_wake_ = MonoClock::now();
  InputSnapshot& in = *current_;
  int num_notes = 0, next_note = 0;
  while (!stop.load(std::memory_order_relaxed)) {
    if (next_note < num_notes) {
      // Statuses of superseded and refused inputs, a few at a time: a list that arrives meanwhile
      // is planned on first (the notes only report; they must not delay a plan).
      watch(MonoClock::now());
      if (queue_->take_latest(in)) handle(in);
      for (int end = std::min(num_notes, next_note + kNotesPerRound); next_note < end; ++next_note) {
        const InputNote& n = notes_[static_cast<std::size_t>(next_note)];
        if (n.superseded) report_superseded(n);
        else refuse(n, n.code, n.detail, false);
      }
      continue;
    }
    std::int64_t unreported = 0;
    const bool got = queue_->pop_until(in, notes_, num_notes, unreported, MonoClock::now() + tick);
    next_note = 0;
    watch(MonoClock::now());
    if (got) handle(in);  // the newest list first; then the statuses of what it superseded
    if (unreported > 0) {
      unreported_ += unreported;
      InputNote marker;
      marker.received = MonoClock::now();
      std::snprintf(note_text_.data(), note_text_.size(),
                    "%lld inputs got no status of their own (hand-off ring full, --queue-slots)",
                    static_cast<long long>(unreported));
      refuse(marker, Status::ERR_OVERLOAD, note_text_.data(), false);
    }
  }
}

DaemonCounters Daemon::counters() const noexcept {
  DaemonCounters c;
  c.received = received_.load();
  c.planned = planned_.load();
  c.fallbacks = fallbacks_.load();
  c.watchdog = watchdog_.load();
  c.late = late_.load();
  c.superseded = superseded_.load();
  c.stale_at_take = stale_at_take_.load();
  c.second_publisher = second_publisher_.load();
  c.unreported = unreported_.load();
  c.stalls = stalls_.load();
  c.longest_stall_ms = longest_stall_ms_.load();
  for (std::size_t i = 0; i < by_code_.size(); ++i) c.by_code[i] = by_code_[i].load();
  return c;
}

std::string Daemon::summary() const {
  const DaemonCounters c = counters();
  std::ostringstream os;
  os << "received " << c.received << ", planned " << c.planned << ", fallbacks " << c.fallbacks << ", watchdog "
     << c.watchdog << ", late " << c.late << ", superseded " << c.superseded << ", stale at take " << c.stale_at_take
     << ", second publisher " << c.second_publisher << ", unreported " << c.unreported << ", stalls " << c.stalls
     << " (longest " << c.longest_stall_ms << " ms); status codes (code: lists):";
  const char* sep = " ";
  for (std::size_t i = 0; i < c.by_code.size(); ++i)
    if (c.by_code[i] > 0) os << std::exchange(sep, ", ") << i << ": " << c.by_code[i];
  return os.str();
}

}  // namespace gnep::lcmd
