// The URDF text checked before and while urdfdom reads it: UTF-8, nesting
// depth, no DOCTYPE or xacro, the joints a tree; urdfdom's own log captured.
#pragma once

#include <urdf_model/model.h>
#include <urdf_world/types.h>

#include <string>

namespace bipedgen::model::loader {

// The URDF as urdfdom reads it, or an InputError naming `urdf_name`.
urdf::ModelInterfaceSharedPtr CheckedUrdf(const std::string& xml, const std::string& urdf_name);

}  // namespace bipedgen::model::loader
