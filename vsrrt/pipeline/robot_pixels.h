#pragma once
// Where a simulated camera sees the robot itself: the wrist camera has the gripper's fingers at fixed
// pixels (they move with it), and features there would match themselves in every image.

#include "vsrrt/common/image.h"
#include "vsrrt/sim/simulator.h"

namespace vsrrt {

/// A 1-channel image of the camera's size: 255 where the first surface seen is a robot geometry, 0
/// elsewhere, in the simulator's current state. One ray (Simulator::CastRay from the optical centre)
/// per `stride` x `stride` block, through the block's first pixel; the block takes its value.
/// @throws vsrrt::Error when stride < 1.
ImageU8 RobotPixels(const Simulator& sim, SimCamera camera, int stride = 2);

}  // namespace vsrrt
