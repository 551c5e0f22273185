// Reading a BVH role map (--bvh-map): which joints of a skeleton play the roles
// of the BVH decomposition (runtime/bvh_reader.h), for skeletons whose names are
// not in the common names' table. docs/gait-files.md describes the format:
//
//   # comment
//   pelvis = Becken
//   left_thigh = OberschenkelLinks
//
// one `role = joint name` a line; roles it does not name are found by the table.
#pragma once

#include <string>
#include <string_view>

#include <bipedgen/runtime/gait_io.h>

namespace bipedgen::runtime {

// Throws bipedgen::InputError (where: path, or path:line:column with column 1 the
// role and 2 the joint name) for: a file that cannot be read, a line that is not
// `role = name`, an unknown role, a role given twice, a role without a name.
BvhJointNames ReadBvhMap(const std::string& path);

// The same on text in memory; `source` names it in messages and in the result.
BvhJointNames ParseBvhMap(std::string_view text, const std::string& source);

}  // namespace bipedgen::runtime
