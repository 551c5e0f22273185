// The three elementary axes of the body's frame: a role's axis in the robot
// model, and the elementary rotations of the derivation (derive/biped/spatial.h).
// Free of Eigen, so the symbolic side includes it without the model's numerics.
#pragma once

namespace bipedgen::model {

// The paper's layout turns yaw about z, roll about x, pitch about y.
enum class Axis { kX, kY, kZ };

}  // namespace bipedgen::model
