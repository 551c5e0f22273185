// The robot generated/'s kernels were derived from (robots/trojnacki2011.urdf
// and its role map), built into the library, so that what needs its values
// without a robot file (runtime::DefaultControllerModel) reads them from the
// robot rather than from copies of its numbers.
#pragma once

#include <bipedgen/model/robot_model.h>

namespace bipedgen::model {

// The shipped robot as LoadRobot reads it from its files (tests/model checks
// both agree), its urdf_path "robots/trojnacki2011.urdf (built in)".
RobotModel ShippedRobot();

}  // namespace bipedgen::model
