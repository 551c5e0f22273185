#include <bipedgen/model/robot_model.h>

namespace bipedgen::model {

Eigen::Vector3d UnitVector(Axis a) noexcept {
  switch (a) {
    case Axis::kX: return Eigen::Vector3d::UnitX();
    case Axis::kY: return Eigen::Vector3d::UnitY();
    case Axis::kZ: return Eigen::Vector3d::UnitZ();
  }
  return Eigen::Vector3d::UnitZ();
}

ServoModel WeightServo(double mass, double reach) noexcept {
  constexpr double kStandardGravity = 9.81;  // [m/s^2], docs/model.md's g
  return EffortServo(mass * kStandardGravity * reach);
}

double RobotModel::TotalMass() const noexcept {
  double m = body.mass;
  for (const LegModel& leg : legs)
    for (const PointMass& s : leg.segments) m += s.mass;
  return m;
}

}  // namespace bipedgen::model
