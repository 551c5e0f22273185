#include <bipedgen/model/rigid_inertia.h>

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include <bipedgen/model/input_error.h>
#include <bipedgen/model/input_text.h>

namespace bipedgen::model {
namespace {

// Principal moments this close to the triangle's edge pass (a thin rod's
// I_x = I_y + I_z up to rounding).
constexpr double kTriangleTolerance = 1e-9;

// The farthest of the segment's joint, its child joint and (for the foot) the
// sole's corners from its centre of mass, in its model frame.
double Reach(const LegModel& leg, int role) {
  const Eigen::Vector3d& c = leg.segments[role].com;
  double reach = c.norm();
  const int k = static_cast<int>(std::find(leg.chain.begin(), leg.chain.end(), static_cast<JointRole>(role)) -
                                 leg.chain.begin());
  if (k + 1 < kJointsPerLeg) {
    reach = std::max(reach, (leg.joints[static_cast<int>(leg.chain[k + 1])].origin_xyz - c).norm());
  } else {
    const FootModel& f = leg.foot;
    for (double sx : {-0.5, 0.5})
      for (double sy : {-0.5, 0.5})
        reach = std::max(reach, (f.sole_center + Eigen::Vector3d(sx * f.length_x, sy * f.width_y, 0.0) - c).norm());
  }
  return reach;
}

// Why the tensor is not a body's, or empty.
std::string Implausibility(const PointMass& m, double reach) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m.inertia, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d l = eig.eigenvalues();  // ascending
  const std::string moments = fmt::format("principal moments {:.6g}, {:.6g}, {:.6g} kg m^2", l[0], l[1], l[2]);
  if (!(l[0] > 0.0)) return "not positive definite (" + moments + ")";
  if (l[2] > (l[0] + l[1]) * (1.0 + kTriangleTolerance))
    return "the largest principal moment exceeds the sum of the other two (" + moments + ")";
  const double gyration = std::sqrt(l[2] / m.mass);
  if (gyration > reach + kGyrationSlack)
    return fmt::format("radius of gyration {:.4g} m beyond the segment's reach {:.4g} m + {:.3g} m ({})", gyration,
                       reach, kGyrationSlack, moments);
  return {};
}

}  // namespace

InertiaModel ParseInertiaModel(std::string_view text, const std::string& where) {
  if (text == "point") return InertiaModel::kPoint;
  if (text == "rigid") return InertiaModel::kRigid;
  throw InputError({.what = "unknown inertia model",
                    .where = where,
                    .expected = "point (the paper's point masses, eq. 5) or rigid (the URDF's inertia tensors)",
                    .got = QuoteForMessage(text),
                    .hint = "--inertia rigid adds each leg link's rate of angular momentum to the ZMP"});
}

const char* InertiaModelName(InertiaModel m) noexcept { return m == InertiaModel::kRigid ? "rigid" : "point"; }

bool SegmentInertias::any() const noexcept {
  for (const auto& leg : tensor)
    for (const Eigen::Matrix3d& t : leg)
      if (!t.isZero(0.0)) return true;
  return false;
}

SegmentInertias RigidInertias(const RobotModel& robot) {
  SegmentInertias out;
  for (int side = 0; side < 2; ++side) {
    const LegModel& leg = robot.legs[side];
    for (int role = 0; role < kJointsPerLeg; ++role) {
      const PointMass& m = leg.segments[role];
      if (m.mass == 0.0 || m.inertia.isZero(0.0)) continue;
      const std::string why = Implausibility(m, Reach(leg, role));
      if (why.empty()) {
        out.tensor[side][role] = m.inertia;
        continue;
      }
      out.warnings.push_back(fmt::format("{}: link '{}': inertia {}; it is taken as a point mass", robot.urdf_path,
                                         m.link, why));
    }
  }
  return out;
}

}  // namespace bipedgen::model
