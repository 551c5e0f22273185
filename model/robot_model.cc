#include "model/robot_model.h"

namespace bipedgen::model {

double RobotModel::TotalMass() const noexcept {
  double m = body.mass;
  for (const LegModel& leg : legs)
    for (const PointMass& s : leg.segments) m += s.mass;
  return m;
}

}  // namespace bipedgen::model
