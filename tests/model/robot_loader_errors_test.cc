// Malformed robots: each case copies the shipped URDF and role map into a temporary
// folder with one defect written in, and requires an InputError that names the file,
// the element and the offending value, with nothing printed.
#include <console_bridge/console.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <bipedgen/model/input_error.h>
#include <bipedgen/model/robot_loader.h>

namespace bipedgen::model {
namespace {

namespace fs = std::filesystem;
using testing::HasSubstr;
using testing::StartsWith;

const std::string kSourceDir = BIPEDGEN_SOURCE_DIR;
const std::string kDataDir = BIPEDGEN_TEST_DATA_DIR;

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

enum class File { kUrdf, kRoles };

// Replace the first `from` inside the element that starts with `element` (the whole
// file when element is empty): `<joint name="L_knee"` ends at `</joint>`.
struct Edit {
  File file;
  std::string element;
  std::string from;
  std::string to;
};

struct ErrorCase {
  std::string name;
  std::vector<Edit> edits;
  File in;            // the file the error must name
  std::string where;  // what `where` says after the file
  std::string what;
  std::string got;
};

void PrintTo(const ErrorCase& c, std::ostream* os) { *os << c.name; }

// One folder per test and process, so parallel ctest runs do not meet.
fs::path TestDir() {
  const testing::TestInfo& t = *testing::UnitTest::GetInstance()->current_test_info();
  std::string name =
      "bipedgen_model_" + std::to_string(getpid()) + "_" + t.test_suite_name() + "_" + t.name();
  for (char& c : name)
    if (c == '/') c = '_';
  return fs::path(testing::TempDir()) / name;
}

// A temporary folder per test with robot.urdf and robot.roles.json in it.
class TempRobot {
 public:
  TempRobot()
      : dir_(TestDir()),
        urdf_(ReadText(kSourceDir + "/robots/trojnacki2011.urdf")),
        roles_(ReadText(kSourceDir + "/robots/trojnacki2011.roles.json")) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~TempRobot() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  std::string UrdfPath() const { return (dir_ / "robot.urdf").string(); }
  std::string RolesPath() const { return (dir_ / "robot.roles.json").string(); }
  std::string Path(File f) const { return f == File::kUrdf ? UrdfPath() : RolesPath(); }

  // False when `from` is not in the element: the fixture drifted from the case.
  bool Apply(const Edit& e) {
    std::string& text = e.file == File::kUrdf ? urdf_ : roles_;
    std::size_t begin = 0, end = text.size();
    if (!e.element.empty()) {
      begin = text.find(e.element);
      if (begin == std::string::npos) return false;
      const std::string tag = e.element.substr(1, e.element.find(' ') - 1);
      end = text.find("</" + tag + ">", begin);
      if (end == std::string::npos) end = text.size();
    }
    const std::size_t at = text.find(e.from, begin);
    if (at == std::string::npos || at + e.from.size() > end) return false;
    text.replace(at, e.from.size(), e.to);
    return true;
  }

  void Write() const {
    WriteText(UrdfPath(), urdf_);
    WriteText(RolesPath(), roles_);
  }
  void WriteUrdfOnly() const { WriteText(UrdfPath(), urdf_); }
  const fs::path& dir() const { return dir_; }

 private:
  fs::path dir_;
  std::string urdf_, roles_;
};

// Runs LoadRobot expecting an InputError; checks that nothing was printed and that
// console_bridge got its handler and level back.
InputError::Parts LoadExpectingError(const std::string& urdf, const std::string& roles = "") {
  console_bridge::OutputHandler* const handler = console_bridge::getOutputHandler();
  const console_bridge::LogLevel level = console_bridge::getLogLevel();
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  InputError::Parts parts;
  bool threw = false;
  try {
    LoadRobot(urdf, roles);
  } catch (const InputError& e) {
    threw = true;
    parts = e.parts();
    EXPECT_THAT(std::string(e.what()), HasSubstr(parts.where));
  }
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(console_bridge::getOutputHandler(), handler);
  EXPECT_EQ(console_bridge::getLogLevel(), level);
  EXPECT_TRUE(threw) << "LoadRobot(" << urdf << ") did not throw InputError";
  return parts;
}

class LoadRobotRejects : public testing::TestWithParam<ErrorCase> {};

TEST_P(LoadRobotRejects, Case) {
  const ErrorCase& c = GetParam();
  TempRobot robot;
  for (const Edit& e : c.edits) ASSERT_TRUE(robot.Apply(e)) << "edit not applicable: " << e.from;
  robot.Write();
  const InputError::Parts p = LoadExpectingError(robot.UrdfPath());
  EXPECT_THAT(p.where, StartsWith(robot.Path(c.in)));
  EXPECT_THAT(p.where, HasSubstr(c.where));
  EXPECT_THAT(p.what, HasSubstr(c.what));
  EXPECT_THAT(p.got, HasSubstr(c.got));
  EXPECT_FALSE(p.expected.empty());
}

Edit Urdf(std::string element, std::string from, std::string to) {
  return {File::kUrdf, std::move(element), std::move(from), std::move(to)};
}
Edit Roles(std::string from, std::string to) {
  return {File::kRoles, "", std::move(from), std::move(to)};
}
const std::string kLKnee = "<joint name=\"L_knee\"";
const std::string kLFoot = "<link name=\"L_foot\">";
const std::string kShin = "<link name=\"L_shin\">";

// Each case: its name and edits, then the file, where, what and got the error must name.
// clang-format off
const ErrorCase kCases[] = {
    // The role map.
    {"MissingRoleKey", {Roles("\"knee\": \"L_knee\",", "")},
     File::kRoles, ": key legs.left.knee", "missing key", "no such key"},
    {"RoleNamesMissingJoint", {Roles("\"knee\": \"L_knee\"", "\"knee\": \"L_kne\"")},
     File::kRoles, ": key legs.left.knee", "no such joint", "'L_kne'"},
    {"JointUsedTwice", {Roles("\"hip_yaw\": \"R_hip_yaw\"", "\"hip_yaw\": \"L_hip_yaw\"")},
     File::kRoles, ": key legs.right.hip_yaw", "two roles", "'L_hip_yaw'"},
    {"UnknownRoleKey", {Roles("\"hip_pitch\":", "\"hip_pich\":")},
     File::kRoles, ": key legs.left.hip_pich", "unknown key", "'hip_pich'"},
    {"BodyLinkMissing", {Roles("\"body_link\": \"body\"", "\"body_link\": \"torso\"")},
     File::kRoles, ": key body_link", "no such link", "'torso'"},
    {"FootLinkMissing", {Roles("\"foot_link\": \"L_foot\"", "\"foot_link\": \"L_fot\"")},
     File::kRoles, ": key legs.left.foot_link", "no such link", "'L_fot'"},
    {"FootLinkNotChildOfAnkleRoll",
     {Roles("\"foot_link\": \"L_foot\"", "\"foot_link\": \"L_ankle\"")},
     File::kRoles, ": key legs.left.foot_link", "not the child", "'L_ankle'"},
    {"SpringRangeEmpty", {Roles("\"h_max\": 0.049", "\"h_max\": 0.039")},
     File::kRoles, ": key spring.h_max", "empty spring range", "0.039"},
    {"NegativeSpringConstant", {Roles("\"k_S\": 300.0", "\"k_S\": -300.0")},
     File::kRoles, ": key spring.k_S", "non-positive spring constant", "-300"},
    {"SpringConstantNotANumber", {Roles("\"k_S\": 300.0", "\"k_S\": \"300\"")},
     File::kRoles, ": key spring.k_S", "not a number", "\"300\""},
    {"ZeroHmin", {Roles("\"h_min\": 0.039", "\"h_min\": 0")},
     File::kRoles, ": key spring.h_min", "non-positive", "0"},
    {"ZeroSpeedLimit",
     {Roles("\"drive_speed_limit_deg_s\": 200.0", "\"drive_speed_limit_deg_s\": 0")},
     File::kRoles, ": key drive_speed_limit_deg_s", "non-positive speed", "0"},
    {"ZeroServoStiffness",
     {Roles("\"drive_speed_limit_deg_s\": 200.0", "\"drive_speed_limit_deg_s\": 200.0, \"servo\": {\"kp_Nm_rad\": 0, \"kd_Nm_s_rad\": 1}")},
     File::kRoles, ": key servo.kp_Nm_rad", "non-positive servo stiffness", "0"},
    {"NegativeServoDamping",
     {Roles("\"drive_speed_limit_deg_s\": 200.0", "\"drive_speed_limit_deg_s\": 200.0, \"servo\": {\"kp_Nm_rad\": 50, \"kd_Nm_s_rad\": -1}")},
     File::kRoles, ": key servo.kd_Nm_s_rad", "negative servo damping", "-1"},
    {"UnknownServoKey",
     {Roles("\"drive_speed_limit_deg_s\": 200.0", "\"drive_speed_limit_deg_s\": 200.0, \"servo\": {\"kp\": 50}")},
     File::kRoles, ": key servo.kp", "unknown key", "'kp'"},
    {"WrongFormatTag", {Roles("bipedgen-roles/1", "bipedgen-roles/2")},
     File::kRoles, ": key format", "wrong format tag", "\"bipedgen-roles/2\""},
    // The missing comma after line 3 is found at the key on line 4.
    {"InvalidJson", {Roles("\"body_link\": \"body\",", "\"body_link\": \"body\"")},
     File::kRoles, ":4:", "invalid JSON", "syntax error"},
    {"NumberBeyondDouble",
     {Roles("\"drive_speed_limit_deg_s\": 200.0", "\"drive_speed_limit_deg_s\": 1e999")},
     File::kRoles, "", "invalid JSON", "1e999"},
    {"RolesNotAnObject", {Roles("{", "[{"), Roles("\"drive_speed_limit_deg_s\": 200.0\n}",
                                                  "\"drive_speed_limit_deg_s\": 200.0\n}]")},
     File::kRoles, "", "not a role map", "array"},

    // Joints.
    {"PrismaticJoint", {Urdf(kLKnee, "type=\"revolute\"", "type=\"prismatic\"")},
     File::kUrdf, ": joint 'L_knee'", "not revolute", "type=\"prismatic\""},
    {"ContinuousJoint", {Urdf(kLKnee, "type=\"revolute\"", "type=\"continuous\"")},
     File::kUrdf, ": joint 'L_knee'", "continuous joint without limits", "type=\"continuous\""},
    {"ContinuousJointWithInvertedLimits",
     {Urdf(kLKnee, "type=\"revolute\"", "type=\"continuous\""),
      Roles("\"drive_speed_limit_deg_s\": 200.0",
            "\"drive_speed_limit_deg_s\": 200.0, \"limits\": {\"L_knee\": {\"lower\": 1, \"upper\": -1, \"velocity\": 3}}")},
     File::kRoles, ": key limits.L_knee", "empty or inverted limits", "lower 1 upper -1"},
        {"PitchAxisIsX",
     {Urdf("<joint name=\"L_hip_pitch\"", "<axis xyz=\"0 1 0\"/>", "<axis xyz=\"1 0 0\"/>")},
     File::kUrdf, ": joint 'L_hip_pitch'", "wrong axis", "xyz=\"1 0 0\""},
    {"AxisNotUnit",
     {Urdf("<joint name=\"R_ankle_pitch\"", "<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 2 0\"/>")},
     File::kUrdf, ": joint 'R_ankle_pitch'", "wrong axis", "xyz=\"0 2 0\""},
        // The left leg names the right leg's hip roll: the chain from L_hip_yaw cannot go on.
    {"LegsCrossedInTheRoleMap", {Roles("\"hip_roll\": \"L_hip_roll\"", "\"hip_roll\": \"X\""),
                                 Roles("\"hip_roll\": \"R_hip_roll\"", "\"hip_roll\": \"L_hip_roll\""),
                                 Roles("\"hip_roll\": \"X\"", "\"hip_roll\": \"R_hip_roll\"")},
     File::kUrdf, ": joint 'R_hip_roll'", "chain order", "parent link 'R_hip_upper'"},
    {"MovableJointOnALeg",
     {Urdf("", "</robot>",
           "<link name=\"L_toe\"/><joint name=\"L_toe_joint\" type=\"revolute\"><parent link=\"L_foot\"/>"
           "<child link=\"L_toe\"/><axis xyz=\"0 1 0\"/>"
           "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint></robot>")},
     File::kUrdf, ": joint 'L_toe_joint'", "movable joint on a leg outside its six roles", "type=\"revolute\""},
    {"BrokenChain", {Urdf(kLKnee, "<parent link=\"L_thigh\"/>", "<parent link=\"L_hip_lower\"/>")},
     File::kUrdf, ": joint 'L_knee'", "chain order", "parent link 'L_hip_lower'"},
            {"InvertedLimits",
     {Urdf(kLKnee, "lower=\"-0.1\" upper=\"2.2\"", "lower=\"2.2\" upper=\"-0.1\"")},
     File::kUrdf, ": joint 'L_knee'", "inverted limits", "lower=\"2.2\" upper=\"-0.1\""},
    {"ZeroVelocityLimit",
     {Urdf("<joint name=\"R_hip_roll\"", "velocity=\"3.490658503988659\"", "velocity=\"0\"")},
     File::kUrdf, ": joint 'R_hip_roll'", "velocity limit", "velocity=\"0\""},
        // Links and masses.
    {"LinkWithoutInertial", {Urdf("<link name=\"L_shin\">", "<inertial>", "<!--"),
                             Urdf("<link name=\"L_shin\">", "</inertial>", "-->")},
     File::kUrdf, ": link 'L_shin'", "no inertial", "no <inertial>"},
    {"BodyWithoutInertial", {Urdf("<link name=\"body\">", "<inertial>", "<!--"),
                             Urdf("<link name=\"body\">", "</inertial>", "-->")},
     File::kUrdf, ": link 'body'", "no inertial", "no <inertial>"},
    {"ZeroMass",
     {Urdf("<link name=\"L_thigh\">", "<mass value=\"0.171\"/>", "<mass value=\"0\"/>")},
     File::kUrdf, ": link 'L_thigh'", "zero mass", "0"},
    {"NegativeMass",
     {Urdf("<link name=\"R_shin\">", "<mass value=\"0.103\"/>", "<mass value=\"-0.103\"/>")},
     File::kUrdf, ": link 'R_shin'", "negative mass", "-0.103"},
    // urdfdom logs "not a float" and would go on with a mass of 0.
    {"MassNotANumber",
     {Urdf("<link name=\"L_ankle\">", "<mass value=\"0.092\"/>", "<mass value=\"nan\"/>")},
     File::kUrdf, "", "urdfdom reported errors", "mass [nan] is not a float"},
        // Links outside the legs: their pose and limits in the role map.
    {"PoseOfALegJoint", {Roles("\"drive_speed_limit_deg_s\": 200.0", "\"drive_speed_limit_deg_s\": 200.0, \"pose\": {\"L_knee\": 0.1}")},
     File::kRoles, ": key pose.L_knee", "pose of a joint that is not a movable joint outside the legs", "a joint of a leg"},
    {"PoseOfAMissingJoint", {Roles("\"drive_speed_limit_deg_s\": 200.0", "\"drive_speed_limit_deg_s\": 200.0, \"pose\": {\"neck\": 0.1}")},
     File::kRoles, ": key pose.neck", "no such joint in the URDF", "'neck'"},
    {"PoseOutsideTheLimits", {Urdf("", "</robot>", "<link name=\"head\"/><joint name=\"neck\" type=\"revolute\"><parent link=\"body\"/><child link=\"head\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint></robot>"), Roles("\"drive_speed_limit_deg_s\": 200.0", "\"drive_speed_limit_deg_s\": 200.0, \"pose\": {\"neck\": 2}")},
     File::kRoles, ": key pose.neck", "pose outside the joint's limits", "2"},
    {"LimitsForAJointOutsideTheLegs", {Urdf("", "</robot>", "<link name=\"head\"/><joint name=\"neck\" type=\"revolute\"><parent link=\"body\"/><child link=\"head\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint></robot>"), Roles("\"drive_speed_limit_deg_s\": 200.0", "\"drive_speed_limit_deg_s\": 200.0, \"limits\": {\"neck\": {\"lower\": -1, \"upper\": 1, \"velocity\": 1}}")},
     File::kRoles, ": key limits.neck", "limits for a joint outside the legs' roles", "'neck'"},
    // The sole from the role map.
    {"SoleNotLevel", {Roles("\"foot_link\": \"L_foot\"", "\"foot_link\": \"L_foot\", \"sole\": {\"length_m\": 0.1, \"width_m\": 0.06, \"center_m\": [0, 0, -0.039], \"normal\": [1, 0, 0]}")},
     File::kRoles, ": key legs.left.sole", "sole not level at the zero pose", "normal 1 0 0"},
    {"SoleLinkNotFixedToTheFoot", {Roles("\"foot_link\": \"L_foot\"", "\"foot_link\": \"L_foot\", \"sole\": {\"length_m\": 0.1, \"width_m\": 0.06, \"link\": \"R_foot\"}")},
     File::kRoles, ": key legs.left.sole.link", "sole link is not fixed to the foot", "'R_foot'"},
    {"SoleWithoutCentreOrLink", {Roles("\"foot_link\": \"L_foot\"", "\"foot_link\": \"L_foot\", \"sole\": {\"length_m\": 0.1, \"width_m\": 0.06}")},
     File::kRoles, ": key legs.left.sole", "sole needs its centre or its link", "neither"},
    {"SoleCentreNotAVector", {Roles("\"foot_link\": \"L_foot\"", "\"foot_link\": \"L_foot\", \"sole\": {\"length_m\": 0.1, \"width_m\": 0.06, \"center_m\": [0, -0.039]}")},
     File::kRoles, ": key legs.left.sole.center_m", "not a vector", "[0,-0.039]"},
    {"SoleOfAMicrometre", {Roles("\"foot_link\": \"L_foot\"", "\"foot_link\": \"L_foot\", \"sole\": {\"length_m\": 1e-6, \"width_m\": 0.06, \"center_m\": [0, 0, -0.039]}")},
     File::kRoles, ": key legs.left.sole", "implausible foot size", "1e-06 x 0.06 m"},
    // Feet.
    {"FootBoxZeroWidth", {Urdf(kLFoot, "size=\"0.1 0.06 0.004\"", "size=\"0.1 0 0.004\"")},
     File::kUrdf, ": link 'L_foot'", "no area", "size=\"0.1 0 0.004\""},
    {"FootWithoutCollision", {Urdf("<link name=\"R_foot\">", "<collision>", "<!--"),
                              Urdf("<link name=\"R_foot\">", "</collision>", "-->")},
     File::kUrdf, ": link 'R_foot'", "no collision", "no <collision>"},
    {"FootBoxRotated",
     {Urdf(kLFoot, "xyz=\"0 0 -0.037\" rpy=\"0 0 0\"", "xyz=\"0 0 -0.037\" rpy=\"0 0 0.3\"")},
     File::kUrdf, ": link 'L_foot'", "rotated", "rpy=\"0 0 0.3\""},
    {"SoleAboveF", {Urdf(kLFoot, "xyz=\"0 0 -0.037\"", "xyz=\"0 0 0.01\"")},
     File::kUrdf, ": link 'L_foot'", "sole not below F", "z=0.008"},

    // urdfdom's own checks.
    {"JointNamesMissingLink",
     {Urdf(kLKnee, "<parent link=\"L_thigh\"/>", "<parent link=\"L_thigh_typo\"/>")},
     File::kUrdf, "", "urdfdom rejected", "L_thigh_typo"},

    // The joints form a tree, which urdfdom does not check (found by fuzz/robot_fuzzer.cc:
    // urdfdom accepted these and leaked the links of a loop; run under scripts/test-sanitize
    // LeakSanitizer checks that they no longer leak).
    {"FixedJointLoop",
     {Urdf("", "</robot>",
           "<link name=\"imu\"/><joint name=\"imu_mount\" type=\"fixed\">"
           "<parent link=\"imu\"/><child link=\"imu\"/></joint></robot>")},
     File::kUrdf, ": joint 'imu_mount'", "joints form a loop", "'imu' -> 'imu' (joint 'imu_mount')"},
    {"LoopBesideAJointNamingAMissingLink",
     {Urdf("", "</robot>",
           "<link name=\"a\"/><link name=\"b\"/>"
           "<joint name=\"a_to_b\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>"
           "<joint name=\"b_to_a\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint>"
           "<joint name=\"z\" type=\"fixed\"><parent link=\"body\"/><child link=\"none\"/></joint>"
           "</robot>")},
     File::kUrdf, ": joint 'a_to_b'", "joints form a loop",
     "'b' -> 'a' -> 'b' (joints 'b_to_a', 'a_to_b')"},
    {"LinkWithTwoParentJoints",
     {Urdf("", "</robot>",
           "<joint name=\"feet_bar\" type=\"fixed\"><parent link=\"L_foot\"/>"
           "<child link=\"R_foot\"/></joint></robot>")},
     File::kUrdf, ": link 'R_foot'", "two parent joints", "'R_ankle_roll' and 'feet_bar'"},

    // Text TinyXml can read (found by fuzz/robot_fuzzer.cc: a character cut off by the end of
    // the text made it read past the end, UrdfCutOffInACharacter below).
    {"UrdfInLatin1", {Urdf("<link name=\"body\">", "<inertial>", "<!-- caf\xE9 --><inertial>")},
     File::kUrdf, ":", "not UTF-8 text", "byte 0xE9"},
};
// clang-format on

INSTANTIATE_TEST_SUITE_P(Malformed, LoadRobotRejects, testing::ValuesIn(kCases),
                         [](const testing::TestParamInfo<ErrorCase>& info) {
                           return info.param.name;
                         });

// ParseRobot's messages name the inputs by the names it was given, the URDF's
// problems first.
TEST(ParseRobotText, NamesTheInputsAsTold) {
  const std::string urdf = ReadText(kSourceDir + "/robots/trojnacki2011.urdf");
  const std::string roles = ReadText(kSourceDir + "/robots/trojnacki2011.roles.json");
  const auto parts = [](const std::string& u, const std::string& r) {
    try {
      ParseRobot(u, r, "in.urdf", "in.roles.json");
    } catch (const InputError& e) {
      return e.parts();
    }
    ADD_FAILURE() << "no InputError";
    return InputError::Parts{};
  };
  EXPECT_EQ(parts("not xml", "").where, "in.urdf");
  EXPECT_THAT(parts(urdf, "{").where, StartsWith("in.roles.json:1:"));
  EXPECT_EQ(parts(urdf, "{\"format\": \"bipedgen-roles/1\"}").where, "in.roles.json: key body_link");
  std::string knee = urdf;
  const std::string axis = "<axis xyz=\"0 1 0\"/>";
  knee.replace(knee.find(axis, knee.find(kLKnee)), axis.size(), "<axis xyz=\"1 0 0\"/>");
  EXPECT_EQ(parts(knee, roles).where, "in.urdf: joint 'L_knee'");
}

TEST(LoadRobotFiles, MissingUrdf) {
  const std::string path = "/nonexistent/bipedgen/robot.urdf";
  const InputError::Parts p = LoadExpectingError(path);
  EXPECT_EQ(p.where, path);
  EXPECT_THAT(p.what, HasSubstr("URDF"));
  EXPECT_EQ(p.got, "no such file");
}

TEST(LoadRobotFiles, MissingDefaultRoleMap) {
  TempRobot robot;
  robot.WriteUrdfOnly();
  const InputError::Parts p = LoadExpectingError(robot.UrdfPath());
  EXPECT_EQ(p.where, robot.RolesPath());
  EXPECT_THAT(p.what, HasSubstr("role map"));
  EXPECT_EQ(p.got, "no such file");
}

TEST(LoadRobotFiles, MissingExplicitRoleMap) {
  TempRobot robot;
  robot.Write();
  const std::string roles = (robot.dir() / "other.roles.json").string();
  const InputError::Parts p = LoadExpectingError(robot.UrdfPath(), roles);
  EXPECT_EQ(p.where, roles);
  EXPECT_EQ(p.got, "no such file");
}

TEST(LoadRobotFiles, DirectoryInsteadOfUrdf) {
  TempRobot robot;
  const InputError::Parts p = LoadExpectingError(robot.dir().string());
  EXPECT_EQ(p.where, robot.dir().string());
  EXPECT_EQ(p.got, "a directory");
}

// Only regular files are read: a device would be read until memory runs out,
// a FIFO would block the loader for ever.
TEST(LoadRobotFiles, DevicesAndFifosAreRefusedUnread) {
  TempRobot robot;
  robot.Write();
  InputError::Parts p = LoadExpectingError("/dev/zero");
  EXPECT_EQ(p.where, "/dev/zero");
  EXPECT_EQ(p.what, "cannot read the URDF file");
  EXPECT_EQ(p.got, "a special file (a character device)");
  p = LoadExpectingError(robot.UrdfPath(), "/dev/zero");
  EXPECT_EQ(p.what, "cannot read the role map file");
  EXPECT_EQ(p.got, "a special file (a character device)");
  const fs::path fifo = robot.dir() / "fifo.urdf";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  p = LoadExpectingError(fifo.string());
  EXPECT_EQ(p.got, "a special file (a FIFO)");
}

TEST(LoadRobotFiles, FilesBeyondTheSizeLimitAreRefusedUnread) {
  TempRobot robot;
  robot.Write();
  fs::resize_file(robot.UrdfPath(), (std::uintmax_t{16} << 20) + 1);  // sparse: nothing to read
  InputError::Parts p = LoadExpectingError(robot.UrdfPath());
  EXPECT_EQ(p.what, "cannot read the URDF file");
  EXPECT_EQ(p.expected, "a file of at most 16 MiB");
  EXPECT_EQ(p.got, "16777217 bytes or more");
  robot.Write();
  fs::resize_file(robot.RolesPath(), (std::uintmax_t{1} << 20) + 1);
  p = LoadExpectingError(robot.UrdfPath());
  EXPECT_EQ(p.expected, "a file of at most 1 MiB");
}

// Markup in comments, CDATA and attribute values is not nesting (TinyXml
// itself rejects a processing instruction holding markup).
TEST(LoadRobotFiles, MarkupInCommentsAndValuesDoesNotCountAsNesting) {
  TempRobot robot;
  std::string deep;
  for (int i = 0; i < 300; ++i) deep += "<a>";
  std::string empty_elements;  // each would open an element if the '>' in its value ended the tag
  for (int i = 0; i < 300; ++i) empty_elements += "<b c=\"x>\"/>";
  ASSERT_TRUE(robot.Apply(
      Urdf(kShin, "<inertial>", "<!-- " + deep + " -->" + empty_elements + "<![CDATA[" + deep + "]]><inertial>")));
  robot.Write();
  EXPECT_NO_THROW(LoadRobot(robot.UrdfPath()));
}

TEST(LoadRobotFiles, UrdfThatIsNotXml) {
  const std::string path = kDataDir + "/not_xml.urdf";
  const InputError::Parts p = LoadExpectingError(path);
  EXPECT_EQ(p.where, path);
  EXPECT_THAT(p.what, HasSubstr("urdfdom rejected"));
  EXPECT_FALSE(p.got.empty());
}

TEST(LoadRobotFiles, UrdfCutOffInACharacter) {
  TempRobot robot;
  robot.Write();
  std::string urdf = ReadText(robot.UrdfPath());
  urdf.erase(urdf.find_last_not_of('\n') + 1);
  const std::size_t lines = std::count(urdf.begin(), urdf.end(), '\n') + 1;
  const std::size_t column = urdf.size() - urdf.rfind('\n');
  WriteText(robot.UrdfPath(), urdf + "\xC3");  // the first of the two bytes of an e-acute
  const InputError::Parts p = LoadExpectingError(robot.UrdfPath());
  EXPECT_EQ(p.where, robot.UrdfPath() + ":" + std::to_string(lines) + ":" + std::to_string(column) +
                         " (byte " + std::to_string(urdf.size() + 1) + ")");
  EXPECT_EQ(p.what, "not UTF-8 text");
  EXPECT_EQ(p.got, "byte 0xC3, a character cut off by the end of the file");
}

TEST(LoadRobotFiles, EmptyUrdf) {
  TempRobot robot;
  WriteText(robot.UrdfPath(), "");
  const InputError::Parts p = LoadExpectingError(robot.UrdfPath());
  EXPECT_EQ(p.where, robot.UrdfPath());
  EXPECT_THAT(p.what, HasSubstr("urdfdom rejected"));
}

// Checks the cases above leave without a test (docs/errors.md lists each
// check with its test).
// clang-format off
// n elements nested in each other, for a URDF's link (urdfdom ignores
// elements it does not know).
std::string Nested(int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += "<a>";
  for (int i = 0; i < n; ++i) s += "</a>";
  return s;
}
const std::string kRobot = "<robot name=\"trojnacki2011\">";

const ErrorCase kMoreCases[] = {
    // "_spring" is a comment key: the object moves aside, a number takes its place.
    {"SpringNotAnObject", {Roles("\"spring\": {", "\"spring\": 300, \"_spring\": {")},
     File::kRoles, ": key spring", "not an object", "300"},
    {"RoleNameNotAString", {Roles("\"knee\": \"L_knee\"", "\"knee\": 5")},
     File::kRoles, ": key legs.left.knee", "not a name", "5"},
        {"FootCollisionACylinder",
     {Urdf(kLFoot, "<box size=\"0.1 0.06 0.004\"/>", "<cylinder radius=\"0.03\" length=\"0.004\"/>")},
     File::kUrdf, ": link 'L_foot'", "not a box", "another geometry"},
    // Physical plausibility: values a double holds that no robot has.
    {"MassOf1e308", {Urdf(kShin, "<mass value=\"0.103\"/>", "<mass value=\"1e308\"/>")},
     File::kUrdf, ": link 'L_shin'", "implausible mass", "1e+308 kg"},
    {"SubnormalMass", {Urdf(kShin, "<mass value=\"0.103\"/>", "<mass value=\"1e-320\"/>")},
     File::kUrdf, ": link 'L_shin'", "implausible mass", "e-321 kg"},
    {"TotalMassOfTenTonnes", {Urdf("<link name=\"body\">", "<mass value=\"0.363\"/>", "<mass value=\"1e4\"/>")},
     File::kUrdf, "", "implausible total mass", "10001.2 kg"},
    {"CentreOfMassAKilometreAway", {Urdf(kShin, "xyz=\"0 0 -0.0525\"", "xyz=\"0 0 -1000\"")},
     File::kUrdf, ": link 'L_shin'", "implausible centre of mass", "xyz=\"0 0 -1000\""},
    // Each value within range, but the battery's mount and centre of mass add up to 190 m.
    {"MassLumpedFarAway",
     {Urdf("", "</robot>",
           "<link name=\"battery\"><inertial><origin xyz=\"0 0 95\"/><mass value=\"1\"/>"
           "<inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/></inertial></link>"
           "<joint name=\"battery_mount\" type=\"fixed\"><origin xyz=\"0 0 95\"/><parent link=\"body\"/>"
           "<child link=\"battery\"/></joint></robot>")},
     File::kUrdf, ": link 'body'", "implausible centre of mass", "139.3"},
    {"InertiaBeyondAnyRobot", {Urdf(kShin, "ixx=\"0\"", "ixx=\"1e20\"")},
     File::kUrdf, ": link 'L_shin'", "implausible inertia", "ixx=1e+20"},
    {"JointOffsetOf1e300", {Urdf(kLKnee, "xyz=\"0 0 -0.105\"", "xyz=\"0 0 -1e300\"")},
     File::kUrdf, ": joint 'L_knee'", "implausible joint offset", "-1e+300"},
    {"FootOf1e300Metres", {Urdf(kLFoot, "<box size=\"0.1 0.06 0.004\"/>", "<box size=\"1e300 0.06 0.004\"/>")},
     File::kUrdf, ": link 'L_foot'", "implausible foot size", "size=\"1e+300 0.06 0.004\""},
    {"FootOfAMicrometre", {Urdf(kLFoot, "<box size=\"0.1 0.06 0.004\"/>", "<box size=\"1e-6 0.06 0.004\"/>")},
     File::kUrdf, ": link 'L_foot'", "implausible foot size", "1e-06"},
    {"FootBoxFarAway", {Urdf(kLFoot, "xyz=\"0 0 -0.037\"", "xyz=\"500 0 -0.037\"")},
     File::kUrdf, ": link 'L_foot'", "implausible foot box origin", "xyz=\"500 0 -0.037\""},
    // XML that would hang, crash or expand TinyXml, and templates it cannot read.
    {"NestedTooDeeply", {Urdf(kShin, "<inertial>", Nested(50000) + "<inertial>")},
     File::kUrdf, ":", "XML nested too deeply", "a <a> element at depth 257"},
    {"EntityDeclarations",
     {Urdf("", "<?xml version=\"1.0\"?>",
           "<?xml version=\"1.0\"?><!DOCTYPE lolz [<!ENTITY lol \"lol\"><!ENTITY lol2 \"&lol;&lol;\">]>")},
     File::kUrdf, ":1:22 (byte 22)", "document type declaration in the URDF", "\"<!DOCTYPE lolz [<...\""},
    {"XacroElement", {Urdf(kShin, "<inertial>", "<xacro:property name=\"m\" value=\"1\"/><inertial>")},
     File::kUrdf, ":", "unexpanded xacro", "a <xacro:property> element"},
    {"XacroNamespace", {Urdf(kRobot, kRobot, "<robot name=\"trojnacki2011\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">")},
     File::kUrdf, ":9:1 (byte", "unexpanded xacro", "the xmlns:xacro namespace"},
};
// clang-format on

INSTANTIATE_TEST_SUITE_P(MoreMalformed, LoadRobotRejects, testing::ValuesIn(kMoreCases),
                         [](const testing::TestParamInfo<ErrorCase>& info) { return info.param.name; });

}  // namespace
}  // namespace bipedgen::model
