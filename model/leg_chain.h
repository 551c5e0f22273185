// One leg read from the URDF: its six role joints found in whatever order the
// URDF chains them from the body, each joint's origin rotation folded into the
// frames at the zero pose, the segments with their fixed children lumped, the sole.
#pragma once

#include <urdf_model/model.h>

#include <map>
#include <string>

#include <bipedgen/model/role_map.h>
#include <bipedgen/model/robot_model.h>

namespace bipedgen::model::loader {

// `used_joints` (joint -> role key) gathers the joints of both legs: a joint serves one role.
LegModel ReadLeg(const urdf::ModelInterface& urdf, const Roles& roles, int side, const std::string& urdf_path,
                 std::map<std::string, std::string>* used_joints);

}  // namespace bipedgen::model::loader
