// Reading BVH motion capture (Biovision hierarchy): the skeleton's joints with
// their offsets and channels, then one row of channel values a frame, decomposed
// into the hip and knee flexion angles a GaitRecording holds (docs/gait-files.md:
// the channels, the joint roles and their name table, the decomposition).
#pragma once

#include <string>
#include <string_view>

#include <bipedgen/runtime/gait_io.h>

namespace bipedgen::runtime {

// The times (frame index * Frame Time, from 0) and the four angles of a BVH text:
// hip_flexion_* positive in flexion, knee_angle_* negative in flexion (OpenSim
// Gait2392's convention), radians in (-pi, pi]. `path` names the input in messages;
// `joints` names the joints of the roles (empty: the common names' table).
// ParseGait and ReadGait call this for a .bvh, then apply the length checks every
// format shares and fill source, format and rate: call those rather than this.
// Throws bipedgen::InputError with path:line:column (column: the token's 1-based
// index in its line, or the field's in a frame's row) for: a missing HIERARCHY,
// ROOT, MOTION, Frames: or Frame Time: line; an unknown keyword; a joint without a
// name, an OFFSET or a closing brace; an OFFSET or CHANNELS given twice or with the
// wrong number of values; an unknown or repeated channel; a hierarchy deeper than
// 256 or with more than 10,000 joints; a non-numeric, non-finite or out-of-range
// number; an OFFSET beyond 1e9; a frame time that is not positive; a frame count
// that is not an integer up to 10,000,000 or differs from the rows; a row with
// another number of values than the hierarchy has channels; a role without its
// joint or with two; role joints out of chain order; a zero-length thigh or shank;
// a rest pose without a vertical axis or with the thighs not side by side.
GaitRecording ParseBvhAngles(std::string_view text, const std::string& path,
                             const BvhJointNames& joints);

}  // namespace bipedgen::runtime
