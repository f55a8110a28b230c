// FCL as the reference: planar ellipses as fcl::Ellipsoid (equal heights, centred at z = 0, so
// the 3-D answers equal the planar ones), and a verifier of a chosen trajectory pair.
// Not for the solver's inner loop: FCL allocates and costs microseconds per call.
#pragma once

#include "gnep/geometry/ellipse.hpp"
#include "gnep/model/game.hpp"

namespace gnep {

bool fcl_collide(const Ellipse& a, const Ellipse& b);
// Unsigned distance [m] between apart ellipses (FCL's GJK on the GST_INDEP solver).
double fcl_distance(const Ellipse& a, const Ellipse& b);
// Signed distance [m]: negative is the penetration depth (FCL's EPA; about 50 us).
double fcl_signed_distance(const Ellipse& a, const Ellipse& b);

// Two footprints as FCL boxes: collision and (when apart) distance [m].
struct FclBoxResult {
  bool collide = false;
  double distance = 0.0;
};
FclBoxResult fcl_boxes(const OrientedBox& a, const OrientedBox& b);

struct FclVerdict {
  bool collision_free = true;
  int first_collision_step = -1;   // first sample whose footprints collide, or -1
  double min_distance = 1e9;       // smallest footprint distance over the horizon [m] (0 if colliding)
};

// Checks the footprints of strategies ki (agent i) and kj (agent j) at every sample with FCL
// boxes. GST_INDEP does not allocate for shapes that are apart.
FclVerdict fcl_verify_pair(const GameModel& model, const GameData& data, int i, int ki, int j, int kj);

}  // namespace gnep
