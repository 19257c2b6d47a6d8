#pragma once
// The object tree's geometry: resolving a pose relative to its parent into the world frame, with
// the position covariance propagated to first order, and extrapolating from the last evidence.
#include "actionpool/worldmodel/object.hpp"

namespace actionpool::worldmodel {

struct Point3 {
  double x = 0, y = 0, z = 0;
};

// The world frame itself: identity, no uncertainty.
WorldPose world_origin();

// p_w = p_P + R_P p_l,  R_w = R_P R_l, with the full pose covariance propagated to first order
// through the Jacobian of the composition (geometry.hpp); an angle variance of π²/3 or more is
// "unknown" and handled explicitly (see kUniformAngleVariance there). The parent's WorldPose
// carries no position-angle cross terms; the library composes whole chains internally.
WorldPose compose(const WorldPose& parent, const Pose& local, const PoseVariance& local_var);

// The pose, given in the world frame, expressed relative to `parent` (inverse of compose).
Pose relative_to(const WorldPose& parent, const Pose& world);

// Readers extrapolate (thesis §5.4: the model stores the present, not predictions):
// place + speed * (now - time), in the parent's frame.
Pose extrapolate(const Object& object, double now);

// The same in the world frame; the position variances grow by process_noise [m²/s] * age and
// the heading variance by heading_noise [rad²/s] * age.
WorldPose extrapolate_world(const Object& object, double now, double process_noise = 0, double heading_noise = 0);

double distance(const Point3& p, const Pose& q);

}  // namespace actionpool::worldmodel
