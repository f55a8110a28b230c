// Template part of plan.hpp.
#pragma once

#include <algorithm>
#include <cmath>

namespace gnep_sim {

template <class Law>
void speed_plan(const gnep::ReferencePath& path, double s0, double v0, int steps, double dt, Law law, Plan* out) {
  out->clear();
  double s = s0, v = v0;
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    const double a = v <= 0.0 ? std::max(law(s, v, t), 0.0) : law(s, v, t);
    const gnep::PathPoint p = path.at(s);
    out->t.push_back(t);
    out->x.push_back(p.x);
    out->y.push_back(p.y);
    out->yaw.push_back(p.yaw);
    out->v.push_back(v);
    out->a.push_back(a);
    out->s.push_back(s);
    out->d.push_back(0.0);
    const double v_next = std::max(v + a * dt, 0.0);
    s += 0.5 * (v + v_next) * dt;
    v = v_next;
  }
}

}  // namespace gnep_sim
