// The replay's verdicts on motions whose outcome physics fixes: a robot
// standing with its CG over its soles stands, one leaning past its toes or
// heels falls over them, and on one foot, moving slowly, the measured centre
// of pressure follows the planned ZMP.
#include <gtest/gtest.h>

#include <cmath>

#include <bipedgen/model/input_error.h>
#include <bipedgen/simulate/engine.h>
#include <bipedgen/simulate/simulation.h>
#include "tests/simulate/synthetic_plan.h"

namespace bipedgen::simulate {
namespace {

using testing::DefaultRobot;
using testing::Joints;
using testing::MakePlan;

constexpr int kHipRoll = 1, kHipPitch = 2, kKnee = 3, kAnklePitch = 4, kAnkleRoll = 5, kRight = 6;

// Both legs straight and leaning by alpha about the ankles (hip pitch alpha,
// ankle pitch -alpha: the soles stay flat, the body moves forward by about
// leg length x sin(alpha)).
testing::Motion Lean(double alpha) {
  return [alpha](double, Joints& q, Joints& qd) {
    q.fill(0.0), qd.fill(0.0);
    for (int leg : {0, kRight}) q[leg + kHipPitch] = alpha, q[leg + kAnklePitch] = -alpha;
  };
}

SimulationResult Replay(const testing::SyntheticPlan& plan) {
  return Simulate(DefaultRobot(), plan.Planned(), SimulationOptions{});
}

// The servos alone, without the feet's give: the verdict's reading of a fall
// (which edge, what first) is checked on the motion as planned. With the give,
// a foot tipping over its toes is also moved by it, and slides first.
SimulationResult PureReplay(const testing::SyntheticPlan& plan) {
  SimulationOptions o;
  o.feet = {};
  return Simulate(DefaultRobot(), plan.Planned(), o);
}

TEST(Simulate, StandsWithTheCgOverTheSoles) {
  const auto plan = MakePlan(DefaultRobot(), Lean(0.0), model::Side::kRight, true, 2.0, 0.02);
  const SimulationResult r = Replay(plan);
  EXPECT_TRUE(r.verdict.stands);
  EXPECT_EQ(r.samples.size(), plan.samples.size());
  EXPECT_LT(r.max_foot_tilt, 0.2 * kRadPerDeg);
  EXPECT_LT(r.drift_max, 1e-3);
  // Standing still, the soles carry the weight.
  const SimSample& last = r.samples.back();
  EXPECT_NEAR(last.force[0].z + last.force[1].z, DefaultRobot().TotalMass() * 9.81, 0.05);
}

TEST(Simulate, StandsLeaningWithTheCgStillOverTheSoles) {
  const auto plan = MakePlan(DefaultRobot(), Lean(0.1), model::Side::kRight, true, 2.0, 0.02);
  ASSERT_LT(plan.samples[0].O_zmp5.x - plan.samples[0].O_F[1].x, 0.04);  // inside the 0.05 m half-length
  EXPECT_TRUE(Replay(plan).verdict.stands);
}

TEST(Simulate, FallsForwardOverTheToesWhenTheCgIsBeyondThem) {
  const auto plan = MakePlan(DefaultRobot(), Lean(0.55), model::Side::kRight, true, 2.0, 0.02);
  ASSERT_GT(plan.samples[0].O_zmp5.x - plan.samples[0].O_F[1].x, 0.055);  // the ZMP beyond the toes
  const SimulationResult r = PureReplay(plan);
  ASSERT_FALSE(r.verdict.stands);
  EXPECT_EQ(r.verdict.direction, "forward");
  EXPECT_NE(r.verdict.edge.find("toe"), std::string::npos) << r.verdict.edge;
  ASSERT_TRUE(r.verdict.has_cause);
  EXPECT_EQ(r.verdict.cause.kind, SimEvent::Kind::kTip);
  EXPECT_LT(r.verdict.fall_time, 2.0);
  // The feet's give does not hold what no foot can.
  const SimulationResult given = Replay(plan);
  EXPECT_FALSE(given.verdict.stands);
  EXPECT_EQ(given.verdict.direction, "forward");
}

TEST(Simulate, FallsBackwardOverTheHeelsWhenTheCgIsBehindThem) {
  const auto plan = MakePlan(DefaultRobot(), Lean(-0.55), model::Side::kRight, true, 2.0, 0.02);
  ASSERT_LT(plan.samples[0].O_zmp5.x - plan.samples[0].O_F[1].x, -0.055);
  const SimulationResult r = Replay(plan);
  ASSERT_FALSE(r.verdict.stands);
  EXPECT_EQ(r.verdict.direction, "backward");
  EXPECT_NE(r.verdict.edge.find("heel"), std::string::npos) << r.verdict.edge;
}

// On the right foot, the left one lifted, the body over the right sole by the
// roll sway (th2 = -th6) and the right leg's pitch; both then move slowly.
testing::Motion OneFoot(double roll, double pitch, double amplitude, double period) {
  return [=](double t, Joints& q, Joints& qd) {
    q.fill(0.0), qd.fill(0.0);
    const double w = 2 * M_PI / period, s = std::sin(w * t), c = w * std::cos(w * t);
    q[kHipPitch] = -0.5, q[kKnee] = 1.0, q[kAnklePitch] = -0.5;  // the left foot 26 mm up, flat
    for (int leg : {0, kRight}) {
      q[leg + kHipRoll] = roll + 0.5 * amplitude * s, qd[leg + kHipRoll] = 0.5 * amplitude * c;
      q[leg + kAnkleRoll] = -q[leg + kHipRoll], qd[leg + kAnkleRoll] = -qd[leg + kHipRoll];
    }
    q[kRight + kHipPitch] = pitch + amplitude * s, qd[kRight + kHipPitch] = amplitude * c;
    q[kRight + kAnklePitch] = -q[kRight + kHipPitch], qd[kRight + kAnklePitch] = -qd[kRight + kHipPitch];
  };
}

TEST(Simulate, SlowSingleSupportCopFollowsThePlannedZmp) {
  const model::RobotModel& robot = DefaultRobot();
  // The roll and pitch that put the static ZMP on the right sole's centre (Newton, numeric Jacobian).
  double roll = -0.1, pitch = 0.0;
  for (int it = 0; it < 20; ++it) {
    auto offset = [&](double r, double p) {
      const auto s = MakePlan(robot, OneFoot(r, p, 0.0, 1.0), model::Side::kRight, false, 0.0, 1.0).samples[0];
      return std::array<double, 2>{s.O_zmp5.x - s.O_F[1].x, s.O_zmp5.y - s.O_F[1].y};
    };
    const auto f = offset(roll, pitch), fr = offset(roll + 1e-6, pitch), fp = offset(roll, pitch + 1e-6);
    const double a = (fr[0] - f[0]) / 1e-6, b = (fp[0] - f[0]) / 1e-6, c = (fr[1] - f[1]) / 1e-6,
                 d = (fp[1] - f[1]) / 1e-6, det = a * d - b * c;
    roll -= (d * f[0] - b * f[1]) / det;
    pitch -= (-c * f[0] + a * f[1]) / det;
  }
  const auto plan = MakePlan(robot, OneFoot(roll, pitch, 0.06, 4.0), model::Side::kRight, false, 4.0, 0.02);
  double worst_x = 0, worst_y = 0;
  for (const auto& s : plan.samples) {
    worst_x = std::max(worst_x, std::abs(s.O_zmp5.x - s.O_F[1].x));
    worst_y = std::max(worst_y, std::abs(s.O_zmp5.y - s.O_F[1].y));
    ASSERT_GT(s.F[0].z - s.F[1].z, robot.spring.h_max - robot.spring.h_min);  // the left sole off the floor
  }
  ASSERT_LT(worst_x, 0.03);  // well inside the 0.100 x 0.060 sole
  ASSERT_LT(worst_y, 0.02);
  ASSERT_GT(worst_x, 0.005);  // and the ZMP does move

  const SimulationResult r = Replay(plan);
  EXPECT_TRUE(r.verdict.stands);
  EXPECT_EQ(r.cop_single_x.samples, static_cast<int>(plan.samples.size()));
  RecordProperty("cop_rms_x_mm", std::to_string(r.cop_single_x.rms * 1e3));
  RecordProperty("cop_rms_y_mm", std::to_string(r.cop_single_y.rms * 1e3));
  EXPECT_LT(r.cop_single_x.rms, 0.002);
  EXPECT_LT(r.cop_single_y.rms, 0.002);
  EXPECT_EQ(r.cop_double_x.samples, 0);
  EXPECT_TRUE(r.events.empty());
}

std::string MessageOf(const testing::SyntheticPlan& plan, const SimulationOptions& o) {
  try {
    Simulate(DefaultRobot(), plan.Planned(), o);
  } catch (const InputError& e) {
    return e.parts().what;
  }
  return "no error";
}

// The same stance swayed the wrong way: the CG beside the right sole, on the
// lifted foot's side, and the robot tips toward it over the sole's inner edge.
TEST(Simulate, FallsSidewaysOverTheInnerEdgeWithTheCgBesideTheSole) {
  const auto plan = MakePlan(DefaultRobot(), OneFoot(-0.05, 0.0, 0.0, 4.0), model::Side::kRight, false, 2.0, 0.02);
  ASSERT_GT(plan.samples[0].O_zmp5.y - plan.samples[0].O_F[1].y, 0.035);  // beyond the 0.030 half-width
  const SimulationResult r = Replay(plan);
  ASSERT_FALSE(r.verdict.stands);
  EXPECT_EQ(r.verdict.direction, "left");
  EXPECT_EQ(r.verdict.edge, "right inner edge");
  EXPECT_EQ(r.verdict.cause.kind, SimEvent::Kind::kTip);
}

TEST(Simulate, RefusesOptionsAndPlansItCannotRun) {
  auto plan = MakePlan(DefaultRobot(), Lean(0.0), model::Side::kRight, true, 0.1, 0.02);
  SimulationOptions o;
  o.engine.timestep = 1e-3;
  EXPECT_EQ(MessageOf(plan, o), "invalid simulation time step");
  o = {};
  o.engine.friction = 0.0;
  EXPECT_EQ(MessageOf(plan, o), "invalid friction coefficient");
  o = {};
  o.engine.contact_time_constant = 1e-4;
  EXPECT_EQ(MessageOf(plan, o), "contact time constant below two time steps");
  auto shuffled = plan;
  std::swap(shuffled.samples[1], shuffled.samples[2]);
  EXPECT_EQ(MessageOf(shuffled, {}), "plan sample times not increasing");
  plan.samples.resize(1);
  EXPECT_EQ(MessageOf(plan, {}), "too short a plan to simulate");
}

// Servos far too stiff for the step: MuJoCo's state blows up, and the
// replay reports it instead of a verdict.
TEST(Simulate, ADivergingSimulationIsAnEngineError) {
  model::RobotModel robot = DefaultRobot();
  for (model::LegModel& leg : robot.legs)
    for (model::JointModel& j : leg.joints) j.servo = {.kp = 1e9, .kd = 0.0}, j.effort_limit = 0.0;
  const auto plan = MakePlan(robot, Lean(0.0), model::Side::kRight, true, 0.5, 0.02);
  SimulationOptions o;
  o.engine.timestep = 5e-4;
  try {
    Simulate(robot, plan.Planned(), o);
    FAIL() << "no error";
  } catch (const EngineError& e) {
    EXPECT_NE(std::string(e.what()).find("diverged"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace bipedgen::simulate
