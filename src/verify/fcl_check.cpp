#include "gnep/verify/fcl_check.hpp"

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace gnep {

namespace {

fcl::Transform3d pose(double x, double y, double yaw) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  tf.translation() = Eigen::Vector3d(x, y, 0.0);
  return tf;
}

// Vertical semi-axis of the planar ellipsoids: equal for both, so the z = 0 sections decide.
constexpr double kHeight = 1.0;

}  // namespace

bool fcl_collide(const Ellipse& a, const Ellipse& b) {
  fcl::Ellipsoidd ea(a.a, a.b, kHeight), eb(b.a, b.b, kHeight);
  fcl::CollisionRequestd req;
  req.gjk_solver_type = fcl::GST_LIBCCD;
  fcl::CollisionResultd res;
  fcl::collide(&ea, pose(a.x, a.y, a.yaw), &eb, pose(b.x, b.y, b.yaw), req, res);
  return res.isCollision();
}

double fcl_distance(const Ellipse& a, const Ellipse& b) {
  fcl::Ellipsoidd ea(a.a, a.b, kHeight), eb(b.a, b.b, kHeight);
  fcl::DistanceRequestd req;
  req.gjk_solver_type = fcl::GST_INDEP;
  req.distance_tolerance = 1e-9;
  fcl::DistanceResultd res;
  fcl::distance(&ea, pose(a.x, a.y, a.yaw), &eb, pose(b.x, b.y, b.yaw), req, res);
  return res.min_distance;
}

double fcl_signed_distance(const Ellipse& a, const Ellipse& b) {
  fcl::Ellipsoidd ea(a.a, a.b, kHeight), eb(b.a, b.b, kHeight);
  fcl::DistanceRequestd req;
  req.enable_signed_distance = true;
  req.enable_nearest_points = true;
  req.gjk_solver_type = fcl::GST_LIBCCD;
  fcl::DistanceResultd res;
  fcl::distance(&ea, pose(a.x, a.y, a.yaw), &eb, pose(b.x, b.y, b.yaw), req, res);
  return res.min_distance;
}

FclVerdict fcl_verify_pair(const IntersectionGame& game, int i, int ki, int j, int kj) {
  FclVerdict v;
  const Vehicle& ci = game.agent(i).vehicle;
  const Vehicle& cj = game.agent(j).vehicle;
  fcl::Boxd bi(ci.length, ci.width, 1.5), bj(cj.length, cj.width, 1.5);
  for (int t = 0; t < game.num_steps(); ++t) {
    const OrientedBox fa = game.footprint(i, ki, t), fb = game.footprint(j, kj, t);
    fcl::CollisionRequestd creq;
    creq.gjk_solver_type = fcl::GST_INDEP;
    fcl::CollisionResultd cres;
    const auto ta = pose(fa.x, fa.y, fa.yaw), tb = pose(fb.x, fb.y, fb.yaw);
    fcl::collide(&bi, ta, &bj, tb, creq, cres);
    if (cres.isCollision()) {
      if (v.collision_free) v.first_collision_step = t;
      v.collision_free = false;
      v.min_distance = 0.0;
      continue;
    }
    fcl::DistanceRequestd dreq;
    dreq.gjk_solver_type = fcl::GST_INDEP;
    fcl::DistanceResultd dres;
    fcl::distance(&bi, ta, &bj, tb, dreq, dres);
    v.min_distance = std::min(v.min_distance, dres.min_distance);
  }
  return v;
}

}  // namespace gnep
