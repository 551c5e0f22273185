// Loading and validating a robot: a URDF (read with urdfdom) and its role map
// (JSON: which joint is hip yaw/roll/pitch, knee, ankle pitch/roll of each leg,
// which link is each foot, the foot spring and the drive speed limit).
#pragma once

#include <string>
#include <string_view>

#include <bipedgen/model/robot_model.h>

namespace bipedgen::model {

// The role map beside a URDF: "<dir>/<stem>.roles.json" for "<dir>/<stem>.urdf".
std::string DefaultRolesPath(const std::string& urdf_path);

// Reads and validates both files. roles_path empty means DefaultRolesPath(urdf_path).
// Each leg is its six role joints (revolute, or continuous with limits in the role
// map) chained from the body link in any order, any unit axis within 45 deg of its
// role's; origin rotations are folded into the model's frames (parallel to the body's
// at the zero pose); every link outside the legs is lumped into the body at the role
// map's pose, links fixed below a segment into it; the sole comes from the role map or
// the foot's box collisions (docs/robot-files.md). Throws bipedgen::InputError naming
// the file, the element and the value for anything else, and for implausible values.
RobotModel LoadRobot(const std::string& urdf_path, const std::string& roles_path = "");

// The same checks on the two files' contents already in memory (LoadRobot reads
// the files, then does this). The names stand for the paths: they start every
// message's `where` and become RobotModel::urdf_path and roles_path.
RobotModel ParseRobot(std::string_view urdf_xml, std::string_view roles_json,
                      const std::string& urdf_name, const std::string& roles_name);

}  // namespace bipedgen::model
