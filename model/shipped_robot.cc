#include <bipedgen/model/shipped_robot.h>

#include <bipedgen/model/robot_loader.h>

namespace bipedgen::model {

namespace shipped_text {
extern const char* const kUrdf;
extern const char* const kRoles;
}  // namespace shipped_text

RobotModel ShippedRobot() {
  return ParseRobot(shipped_text::kUrdf, shipped_text::kRoles, "robots/trojnacki2011.urdf (built in)",
                    "robots/trojnacki2011.roles.json (built in)");
}

}  // namespace bipedgen::model
