// The robot loader (model/robot_loader.h) on arbitrary bytes: the URDF, a NUL
// byte, then the role map (no NUL: all URDF, an empty role map). The seeds in
// fuzz/corpus/robot/ are real pairs joined that way (fuzz/seed-corpus).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "fuzz/fuzz_check.h"
#include <bipedgen/model/robot_loader.h>
#include <bipedgen/model/robot_model.h>

namespace {

using bipedgen::fuzz::Require;

// The plausible ranges of docs/robot-files.md.
bool Within100m(const Eigen::Vector3d& v) { return v.allFinite() && v.cwiseAbs().maxCoeff() <= 100.0; }

void CheckMass(const bipedgen::model::PointMass& m) {
  Require(!m.link.empty() && std::isfinite(m.mass) && m.mass > 0.0 && m.com.allFinite(),
          "a point mass without link, finite positive mass or finite CoM");
  Require(m.mass >= 1e-6 && m.mass <= 1e4 && Within100m(m.com), "a point mass outside the plausible ranges");
}

// What LoadRobot promises of a robot it accepts (docs/robot-files.md).
void CheckRobot(const bipedgen::model::RobotModel& r) {
  CheckMass(r.body);
  for (const auto& leg : r.legs) {
    for (const auto& j : leg.joints) {
      Require(!j.name.empty() && j.origin_xyz.allFinite(), "a joint without name or finite origin");
      Require(Within100m(j.origin_xyz), "a joint origin beyond 100 m");
      Require(std::isfinite(j.lower) && std::isfinite(j.upper) && j.lower < j.upper,
              "joint limits not finite and increasing");
      Require(std::isfinite(j.velocity_limit) && j.velocity_limit > 0.0,
              "joint velocity limit not positive");
    }
    for (const auto& s : leg.segments) CheckMass(s);
    Require(leg.foot.sole_center.allFinite() && leg.foot.sole_center.z() < 0.0,
            "sole not finite or not below F");
    Require(leg.foot.length_x > 0.0 && leg.foot.width_y > 0.0, "foot without area");
    Require(leg.foot.length_x >= 1e-3 && leg.foot.length_x <= 10.0 && leg.foot.width_y >= 1e-3 &&
                leg.foot.width_y <= 10.0,
            "foot size outside 1 mm to 10 m");
  }
  const auto& s = r.spring;
  Require(s.k_S > 0.0 && s.h_min > 0.0 && s.h_min < s.h_max && std::isfinite(s.h_max),
          "spring constants out of range");
  Require(std::isfinite(r.drive_speed_limit) && r.drive_speed_limit > 0.0,
          "drive speed limit not positive");
  Require(std::isfinite(r.TotalMass()) && r.TotalMass() > 0.0, "total mass not positive");
  Require(r.TotalMass() >= 1e-3 && r.TotalMass() <= 1e4, "total mass outside 1 g to 10 t");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = input.find('\0');
  const std::string_view urdf = input.substr(0, nul);
  const std::string_view roles = nul == std::string_view::npos ? "" : input.substr(nul + 1);
  const std::string urdf_name = "fuzz.urdf", roles_name = "fuzz.roles.json";
  bipedgen::fuzz::ExpectValueOrInputError(
      [&] { CheckRobot(bipedgen::model::ParseRobot(urdf, roles, urdf_name, roles_name)); },
      {urdf_name, roles_name});
  return 0;
}
