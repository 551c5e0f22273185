// Links' inertials as point masses with their tensors, and the exact lumping of
// rigidly joined links into one: the links outside the legs into the body (at
// the role map's pose), a leg link's fixed children into its segment.
#pragma once

#include <urdf_model/model.h>

#include <map>
#include <set>
#include <string>
#include <vector>

#include <bipedgen/model/loader_support.h>
#include <bipedgen/model/robot_model.h>

namespace bipedgen::model::loader {

// The link's inertial in its own frame (tensor turned into the link's axes),
// checked to be finite and plausible; mass 0 for a link without <inertial>.
// `required`: a missing inertial or a mass <= 0 is an error (`what_for` says why).
PointMass LinkMass(const urdf::ModelInterface& urdf, const std::string& link_name, const std::string& urdf_path,
                   bool required, const std::string& what_for);

// `m` seen from a frame in which its link's frame is `f`.
PointMass Moved(const PointMass& m, const Frame& f);

// One rigid body with the same mass, centre of mass and inertia about it as
// the parts (all in one frame). Parts without mass add nothing; a single
// massive part is returned as it is, digit for digit.
PointMass Lumped(const std::string& link, const std::vector<PointMass>& parts);

// `m` if its centre of mass is within the plausible range of its link's model
// frame (lumping and turning frames can move it beyond what each URDF value is).
PointMass PlausiblyPlaced(PointMass m, const std::string& urdf_path);

// The links below `link` reached through fixed joints only, with their frames
// in `link`'s; a movable joint among them is refused (it is on a leg but has
// no role).
std::vector<std::pair<std::string, Frame>> FixedDescendants(const urdf::ModelInterface& urdf,
                                                           const std::string& link,
                                                           const std::set<std::string>& stop_at_joints,
                                                           const std::string& urdf_path);

// The body: every link that is not in a leg (below `leg_roots`, the legs'
// first joints), placed at the role map's pose (0 for joints it does not
// name) relative to the body link, lumped. `body_links` gets their names,
// the body link first.
PointMass LumpBody(const urdf::ModelInterface& urdf, const std::string& body_link,
                   const std::set<std::string>& leg_roots, const std::set<std::string>& leg_joints,
                   const std::map<std::string, double>& pose, const std::string& roles_path,
                   const std::string& urdf_path, std::vector<std::string>* body_links);

}  // namespace bipedgen::model::loader
