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

// Vertical semi-axis of the planar ellipsoids: equal for both, so the z = 0 sections decide
// overlap and distance. For penetration depth, tall ellipsoids keep a vertical escape (depth
// 2 kTallHeight) from being shorter than the planar one.
constexpr double kHeight = 1.0;
constexpr double kTallHeight = 100.0;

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
  fcl::Ellipsoidd ea(a.a, a.b, kTallHeight), eb(b.a, b.b, kTallHeight);
  fcl::DistanceRequestd req;
  req.enable_signed_distance = true;
  req.enable_nearest_points = true;
  req.gjk_solver_type = fcl::GST_LIBCCD;
  fcl::DistanceResultd res;
  fcl::distance(&ea, pose(a.x, a.y, a.yaw), &eb, pose(b.x, b.y, b.yaw), req, res);
  return res.min_distance;
}

FclBoxResult fcl_boxes(const OrientedBox& a, const OrientedBox& b) {
  FclBoxResult r;
  fcl::Boxd ba(2.0 * a.half_length, 2.0 * a.half_width, 1.5), bb(2.0 * b.half_length, 2.0 * b.half_width, 1.5);
  const auto ta = pose(a.x, a.y, a.yaw), tb = pose(b.x, b.y, b.yaw);
  fcl::CollisionRequestd creq;
  creq.gjk_solver_type = fcl::GST_INDEP;
  fcl::CollisionResultd cres;
  fcl::collide(&ba, ta, &bb, tb, creq, cres);
  r.collide = cres.isCollision();
  if (!r.collide) {
    fcl::DistanceRequestd dreq;
    dreq.gjk_solver_type = fcl::GST_INDEP;
    fcl::DistanceResultd dres;
    fcl::distance(&ba, ta, &bb, tb, dreq, dres);
    r.distance = dres.min_distance;
  }
  return r;
}

FclVerdict fcl_verify_pair(const GameModel& model, const GameData& data, int i, int ki, int j, int kj) {
  FclVerdict v;
  for (int t = 0; t < model.num_steps(); ++t) {
    const FclBoxResult r = fcl_boxes(footprint(model, data, i, ki, t), footprint(model, data, j, kj, t));
    if (r.collide) {
      if (v.collision_free) v.first_collision_step = t;
      v.collision_free = false;
      v.min_distance = 0.0;
    } else {
      v.min_distance = std::min(v.min_distance, r.distance);
    }
  }
  return v;
}

}  // namespace gnep
