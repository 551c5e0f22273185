// Loading and validating a robot: a URDF (read with urdfdom) and its role map
// (JSON: which joint is hip yaw/roll/pitch, knee, ankle pitch/roll of each leg,
// which link is each foot, the foot spring and the drive speed limit).
#pragma once

#include <string>
#include <string_view>

#include "model/robot_model.h"

namespace bipedgen::model {

// The role map beside a URDF: "<dir>/<stem>.roles.json" for "<dir>/<stem>.urdf".
std::string DefaultRolesPath(const std::string& urdf_path);

// Reads and validates both files. roles_path empty means DefaultRolesPath(urdf_path).
// Throws bipedgen::InputError naming the file, the element and the value for:
// a missing or unreadable file, a URDF urdfdom rejects, a role map that is not
// valid JSON or lacks a key, a role naming a joint or link that does not exist,
// a joint that is not revolute or turns about the wrong axis (yaw z, roll x,
// pitch y) or has a non-zero rpy, a chain that is not two legs of six revolute
// joints from the body link down to the foot link in role order, inverted or
// empty joint limits, a non-positive mass, length, foot size, spring constant or
// speed limit, h_min >= h_max.
RobotModel LoadRobot(const std::string& urdf_path, const std::string& roles_path = "");

// The same checks on the two files' contents already in memory (LoadRobot reads
// the files, then does this). The names stand for the paths: they start every
// message's `where` and become RobotModel::urdf_path and roles_path.
RobotModel ParseRobot(std::string_view urdf_xml, std::string_view roles_json,
                      const std::string& urdf_name, const std::string& roles_name);

}  // namespace bipedgen::model
