#pragma once
// The uTasks that work through the robot's hardware (SPEC §6, thesis §6.2.2 and §7.2): they use
// only hal::Robot — its Resources, camera, speaker, world model and image store — so they run the
// same on the simulator and on hardware. Parameters, returns and errors: hal/utasks/README.md.
//   Goto             base: reserve the base to (x, y[, theta]) or to an object
//   PtuLookAt        ptu: pan/tilt/zoom, or look at an object or a world point
//   TakeImage        ptu + camera: optionally point, then capture into the robot's ImageStore
//   ComputeWallShots thesis Fig. 7.13: a wall segment's shot locations and image centres
//   StitchImages     rectify the shots onto the wall plane and blend them into one texture
//   StoreTexture     world model: store a stored image as an object's texture
//   TrackHuman       ptu: keep the camera on a human until aborted or the human is gone
//   SearchObject     ptu: random views until the world model shows fresh evidence of the object
//   Say              speaker
// Each is registered under category "" (usable as base_uTaskGoto, PS_uTaskGoto, ...); the
// Resource it reserves is its `resource` parameter, by default "base" or "ptu" as listed.
#include "actionpool/hal/utask.hpp"

namespace actionpool::utasks {

void register_hal_utasks(hal::UTaskRegistry& registry);

}  // namespace actionpool::utasks
