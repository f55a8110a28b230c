#include "gnep_sim/trace.hpp"

#include <cstdio>
#include <memory>
#include <string>

namespace gnep_sim {

namespace {
struct FileCloser {
  void operator()(std::FILE* f) const noexcept { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

void car(std::FILE* f, const CarState& c, const Frenet& fr) {
  std::fprintf(f, ",%.4f,%.4f,%.5f,%.4f,%.4f,%.4f,%.4f,%.4f", c.x, c.y, c.yaw, c.v, c.a, c.steer, fr.s, fr.d);
}
}  // namespace

bool write_trace(const RunRecord& rec, const std::string& stem) {
  File tf(std::fopen((stem + "_trace.csv").c_str(), "w"));
  if (!tf) return false;
  const std::size_t cars = rec.rows.empty() ? 2 : rec.rows.front().cars.size();
  std::string extra;  // the columns of agents 2.. (more than two cars)
  for (std::size_t i = 2; i < cars; ++i) {
    const std::string c = "car" + std::to_string(i) + "_";
    for (const char* col : {"x", "y", "yaw", "v", "a", "steer", "s", "d", "zone_a", "zone_b", "yielding", "offset_target"})
      extra += "," + c + col;
  }
  std::fprintf(tf.get(),
               "t,ego_x,ego_y,ego_yaw,ego_v,ego_a,ego_steer,ego_s,ego_d,opp_x,opp_y,opp_yaw,opp_v,opp_a,opp_steer,opp_s,"
               "opp_d,ego_zone_a,ego_zone_b,opp_zone_a,opp_zone_b,clearance,status,solver_ms,j_exact,evaluations,"
               "ego_strategy,opp_strategy,human_yielding,human_offset_target%s\n",
               extra.c_str());
  for (const TraceRow& r : rec.rows) {
    std::fprintf(tf.get(), "%.3f", r.t);
    car(tf.get(), r.cars[0], r.frenet[0]);
    car(tf.get(), r.cars[1], r.frenet[1]);
    std::fprintf(tf.get(), ",%.4f,%.4f,%.4f,%.4f,%.4f,%s,%.4f,%.6g,%lld,%d,%d,%d,%.4f", r.zone_a[0], r.zone_b[0],
                 r.zone_a[1], r.zone_b[1], r.clearance, r.result.status.c_str(), r.result.solver_ms, r.result.j_exact,
                 static_cast<long long>(r.result.evaluations), r.result.ego_strategy, r.result.opp_strategy,
                 r.human_yielding[1] ? 1 : 0, r.human_offset_target[1]);
    for (std::size_t i = 2; i < r.cars.size(); ++i) {
      car(tf.get(), r.cars[i], r.frenet[i]);
      std::fprintf(tf.get(), ",%.4f,%.4f,%d,%.4f", r.zone_a[i], r.zone_b[i], r.human_yielding[i] ? 1 : 0,
                   r.human_offset_target[i]);
    }
    std::fputc('\n', tf.get());
  }
  File mf(std::fopen((stem + "_map.csv").c_str(), "w"));
  if (!mf) return false;
  std::fprintf(mf.get(), "layer,k,x,y\n");
  auto layer = [&](const std::string& name, const std::vector<double>& xs, const std::vector<double>& ys) {
    for (std::size_t k = 0; k < xs.size(); ++k) std::fprintf(mf.get(), "%s,%zu,%.4f,%.4f\n", name.c_str(), k, xs[k], ys[k]);
  };
  const RunMap& m = rec.map;
  layer("boundary", m.boundary_x, m.boundary_y);
  for (std::size_t i = 0; i < m.path_x.size(); ++i)
    layer(i == 0 ? "ego_path" : i == 1 ? "opp_path" : "car" + std::to_string(i) + "_path", m.path_x[i], m.path_y[i]);
  layer("ego_zone", {m.ego_zone[0], m.ego_zone[2]}, {m.ego_zone[1], m.ego_zone[3]});
  layer("opp_zone", {m.opp_zone[0], m.opp_zone[2]}, {m.opp_zone[1], m.opp_zone[3]});
  File pf(std::fopen((stem + "_plans.csv").c_str(), "w"));
  if (!pf) return false;
  std::fprintf(pf.get(), "cycle,t,who,k,tau,x,y,yaw,v\n");
  for (std::size_t c = 0; c < rec.plans.size(); ++c) {
    const Plan& p = rec.plans[c];
    const double t0 = c < rec.rows.size() ? rec.rows[c].t : 0.0;
    for (int k = 0; k < p.size(); ++k)
      std::fprintf(pf.get(), "%zu,%.3f,ego,%d,%.3f,%.4f,%.4f,%.5f,%.4f\n", c, t0, k, p.t[k], p.x[k], p.y[k], p.yaw[k],
                   p.v[k]);
    for (std::size_t k = 0; k < p.opp_x.size(); ++k)
      std::fprintf(pf.get(), "%zu,%.3f,opp,%zu,%.3f,%.4f,%.4f,%.5f,%.4f\n", c, t0, k, k < p.t.size() ? p.t[k] : 0.0,
                   p.opp_x[k], p.opp_y[k], p.opp_yaw[k], p.opp_v[k]);
  }
  return true;
}

}  // namespace gnep_sim
