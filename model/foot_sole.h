// The sole of a foot in the model's foot frame (parallel to the body's at the
// zero pose, origin F): from the role map's sole (centre and normal, or a link
// marking it), else from the foot link's box collisions.
#pragma once

#include <urdf_model/model.h>

#include <Eigen/Core>
#include <string>

#include <bipedgen/model/role_map.h>
#include <bipedgen/model/robot_model.h>

namespace bipedgen::model::loader {

// `foot_axes` turns the foot link's own frame into the model's foot frame.
FootModel ReadSole(const urdf::ModelInterface& urdf, const std::string& foot_link, const Eigen::Matrix3d& foot_axes,
                   const LegRoles& roles, int side, const Roles& all_roles, const std::string& urdf_path);

}  // namespace bipedgen::model::loader
