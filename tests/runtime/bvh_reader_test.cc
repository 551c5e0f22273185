// The BVH reader (runtime/bvh_reader.h) through ParseGait/ReadGait: known angles
// from small hand-written skeletons (the sign of each angle, the channels' order,
// the up axis, the root's rotation), the role map (runtime/bvh_map.h) and the two
// CMU walks in data/gait/. Malformed files: bvh_errors_test.cc.
#include <bipedgen/runtime/bvh_reader.h>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <bipedgen/model/input_error.h>
#include <bipedgen/runtime/bvh_map.h>
#include <bipedgen/runtime/gait_io.h>
#include "tests/runtime/bvh_skeleton.h"
#include "tests/support/temp_dir.h"

namespace bipedgen::runtime {
namespace {

using namespace bvh_test;  // NOLINT(google-build-using-namespace): the tests' own skeleton
namespace fs = std::filesystem;

// --- angles ---------------------------------------------------------------------------

TEST(BvhAngles, ThighForwardIsHipFlexionAndShankBackIsNegativeKneeAngle) {
  const GaitRecording g = Parse(Bvh(Layout{}, kTwoFrames));
  EXPECT_EQ(g.format, "bvh");
  EXPECT_EQ(g.source, "walk.bvh");
  ExpectTwoFramesAngles(g);
}

TEST(BvhAngles, TimesAreFrameIndexTimesFrameTime) {
  const GaitRecording g = Parse(Bvh(Layout{}, {{}, {}, {}, {}}, "0.25"));
  ASSERT_EQ(g.size(), 4);
  EXPECT_EQ(g.time, (std::vector<double>{0.0, 0.25, 0.5, 0.75}));
  EXPECT_NEAR(g.sample_rate_hz, 4.0, 1e-12);
}

// Each rotation about its own axis, composed in the listed order: listed Z Y X, the
// thigh's R = Rz Ry Rx turns it forward (Rx) and then about the vertical (Ry 90 deg),
// so it points sideways: no flexion. Listed X Y Z, R = Rx Ry Rz turns it about its own
// length first (no effect on its direction) and then forward: 30 deg of flexion.
TEST(BvhAngles, RotationChannelsComposeInTheListedOrder) {
  const std::vector<Pose> frames = {{}, {{kLeftUpLeg, {-30, 90, 0}}}};
  Layout zyx;
  const GaitRecording a = Parse(Bvh(zyx, frames));
  EXPECT_NEAR(a.hip_flexion_left[1], 0.0, kTol);
  Layout xyz;
  xyz.rotations = "Xrotation Yrotation Zrotation";
  const GaitRecording b = Parse(Bvh(xyz, frames));
  EXPECT_NEAR(b.hip_flexion_left[1], 30 * kDeg, kTol);
}

// One rotation a joint: the order of the channels does not matter.
TEST(BvhAngles, AnotherChannelOrderGivesTheSameAngles) {
  Layout l;
  l.rotations = "Yrotation Xrotation Zrotation";
  ExpectTwoFramesAngles(Parse(Bvh(l, kTwoFrames)));
}

TEST(BvhAngles, ZUpSkeletonGivesTheSameAngles) {
  Layout l;
  l.z_up = true;
  l.rotations = "Xrotation Yrotation Zrotation";
  ExpectTwoFramesAngles(Parse(Bvh(l, kTwoFrames)));
}

// Hip flexion is the thigh's in the pelvis's frame: turning the root (90 deg of yaw,
// 10 deg of pitch, 5 of roll) turns the legs with it and changes no angle.
TEST(BvhAngles, RotatedRootGivesTheSameAngles) {
  for (const std::array<double, 3> root :
       {std::array<double, 3>{0, 90, 0}, std::array<double, 3>{-10, 90, 5}}) {
    std::vector<Pose> frames = kTwoFrames;
    for (Pose& p : frames) p[kHips] = root;
    ExpectTwoFramesAngles(Parse(Bvh(Layout{}, frames)));
  }
}

// The pelvis tilted forward with the thigh kept vertical in the world is hip flexion.
TEST(BvhAngles, PelvisTiltIsHipAngle) {
  const GaitRecording g =
      Parse(Bvh(Layout{}, {{}, {{kHips, {20, 0, 0}}, {kLeftUpLeg, {-20, 0, 0}}}}));
  EXPECT_NEAR(g.hip_flexion_left[1], 20 * kDeg,
              kTol);                               // the pelvis back by 20, the thigh ahead of it
  EXPECT_NEAR(g.hip_flexion_right[1], 0.0, kTol);  // turned with the pelvis
  EXPECT_NEAR(g.knee_angle_left[1], 0.0, kTol);
}

// Angles beyond half a turn wrap into (-pi, pi]; a knee folded 170 deg stays -170.
TEST(BvhAngles, AnglesWrapIntoHalfOpenTurn) {
  const GaitRecording g = Parse(Bvh(
      Layout{},
      {{}, {{kLeftUpLeg, {-200, 0, 0}}, {kLeftLeg, {170, 0, 0}}, {kRightUpLeg, {-180, 0, 0}}}}));
  EXPECT_NEAR(g.hip_flexion_left[1], -160 * kDeg, 1e-9);
  EXPECT_NEAR(g.knee_angle_left[1], -170 * kDeg, 1e-9);
  EXPECT_NEAR(std::abs(g.hip_flexion_right[1]), std::numbers::pi, 1e-9);
  for (const auto* v :
       {&g.hip_flexion_left, &g.hip_flexion_right, &g.knee_angle_left, &g.knee_angle_right})
    for (const double a : *v) EXPECT_TRUE(a > -std::numbers::pi && a <= std::numbers::pi) << a;
}

// Translations (the root's, or a joint's own) turn no segment.
TEST(BvhAngles, PositionChannelsDoNotChangeTheAngles) {
  std::string text = Bvh(Layout{}, kTwoFrames);
  text = Replace(text, "\n0 0 0 0 0 0 0 0 -30", "\n12.5 -3 40 0 0 0 0 0 -30");
  ExpectTwoFramesAngles(Parse(text));
}

TEST(BvhAngles, CrlfAndMixedLineEndingsReadTheSame) {
  const std::string lf = Bvh(Layout{}, kTwoFrames);
  std::string crlf, mixed;
  int line = 0;
  for (const char c : lf) {
    crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
    mixed += c == '\n' && ++line % 3 ? std::string("\r\n") : std::string(1, c);
  }
  ExpectTwoFramesAngles(Parse(crlf));
  ExpectTwoFramesAngles(Parse(mixed));
  ExpectTwoFramesAngles(Parse("\xEF\xBB\xBF" + lf + "\n\n"));  // a byte-order mark, trailing blanks
}

// The roles by the common names, in any case, after a namespace prefix; and joints
// between the pelvis and a thigh (CMU's LHipJoint) are passed through.
TEST(BvhAngles, CommonSkeletonNamesAreFound) {
  const std::vector<std::array<std::string, 7>> families = {
      {"mixamorig:Hips", "mixamorig:LeftUpLeg", "mixamorig:LeftLeg", "mixamorig:LeftFoot",
       "mixamorig:RightUpLeg", "mixamorig:RightLeg", "mixamorig:RightFoot"},
      {"Pelvis", "L_Hip", "L_Knee", "L_Ankle", "R_Hip", "R_Knee", "R_Ankle"},
      {"hip", "lThigh", "lShin", "lFoot", "rThigh", "rShin", "rFoot"},
      {"PELVIS", "LeftThigh", "LeftShin", "LeftFoot", "RightThigh", "RightShin", "RightFoot"},
  };
  for (const auto& names : families) {
    Layout l;
    l.names = names;
    ExpectTwoFramesAngles(Parse(Bvh(l, kTwoFrames)));
  }
  // A joint without channels between the hips and the left thigh.
  std::string text = Bvh(Layout{}, kTwoFrames);
  text = Replace(
      text, "\tJOINT LeftUpLeg\n\t{\n\t\tOFFSET 1 -1 0\n",
      "\tJOINT LHipJoint\n\t{\n\tOFFSET 0.5 0 0\n\tJOINT LeftUpLeg\n\t{\n\t\tOFFSET 0.5 -1 0\n");
  text = Replace(text, "\t}\n\tJOINT RightUpLeg", "\t}\n\t}\n\tJOINT RightUpLeg");
  ExpectTwoFramesAngles(Parse(text));
}

// --- the role map ---------------------------------------------------------------------

class BvhMapTest : public test_support::TempDirTest {
 protected:
  BvhMapTest() : TempDirTest("bipedgen_bvh") {}
};

TEST_F(BvhMapTest, MapNamesTheRolesOfAnotherSkeleton) {
  Layout l;
  l.names = {"Becken",         "Oberschenkel L",  "Unterschenkel_L", "Fuss_L",
             "Oberschenkel R", "Unterschenkel_R", "RightFoot"};
  const std::string bvh = Write("walk.bvh", Bvh(l, kTwoFrames));
  const std::string map = Write("german.map",
                                "# roles of the German skeleton\n"
                                "pelvis = Becken\r\n"
                                "  left_thigh=Oberschenkel L\n"
                                "left_shank = Unterschenkel_L\n\n"
                                "left_foot = Fuss_L\n"
                                "right_thigh = Oberschenkel R\n"
                                "right_shank = Unterschenkel_R\n");  // right_foot: by the table
  GaitReadOptions o = Lenient();
  o.bvh_joints = ReadBvhMap(map);
  EXPECT_EQ(o.bvh_joints.left_thigh, "Oberschenkel L");
  EXPECT_EQ(o.bvh_joints.right_foot, "");
  EXPECT_EQ(o.bvh_joints.source, map);
  ExpectTwoFramesAngles(ReadGait(bvh, o));

  // Without the map the German names are not found.
  const InputError e = ExpectError(Bvh(l, kTwoFrames));
  ExpectParts(e, "no joint for role pelvis", "bad.bvh", "Becken, Oberschenkel L");
  EXPECT_THAT(e.parts().hint, HasSubstr("--bvh-map"));
}

TEST_F(BvhMapTest, MapNamingAMissingJointIsReported) {
  GaitReadOptions o = Lenient();
  o.bvh_joints = ParseBvhMap("left_thigh = leftupleg\n", "my.map");
  const InputError e = ExpectError(Bvh(Layout{}, kTwoFrames), o);
  ExpectParts(e, "no joint for role left_thigh", "bad.bvh", "Hips, LeftUpLeg");
  EXPECT_THAT(e.parts().hint, HasSubstr("case-sensitive"));
  o.bvh_joints = ParseBvhMap("left_thigh = Knie\n", "my.map");
  EXPECT_THAT(ExpectError(Bvh(Layout{}, kTwoFrames), o).parts().hint,
              HasSubstr("the role map my.map"));
}

TEST_F(BvhMapTest, UnreadableMap) {
  const InputError missing = [&] {
    try {
      ReadBvhMap((dir_ / "none.map").string());
    } catch (const InputError& e) {
      return e;
    }
    return InputError({});
  }();
  ExpectParts(missing, "cannot read the BVH role map", (dir_ / "none.map").string(),
              "no such file");
  try {
    ReadBvhMap(dir_.string());
    ADD_FAILURE() << "a directory read as a map";
  } catch (const InputError& e) {
    ExpectParts(e, "cannot read the BVH role map", dir_.string(), "a directory");
  }
}

TEST_F(BvhMapTest, MalformedMapLines) {
  const auto error = [](const std::string& text) {
    try {
      ParseBvhMap(text, "m.map");
    } catch (const InputError& e) {
      return e;
    }
    ADD_FAILURE() << text;
    return InputError({});
  };
  ExpectParts(error("pelvis = Hips\nleft_thigh LeftUpLeg\n"), "not a role line", "m.map:2:1",
              "\"left_thigh LeftUpLeg\"");
  ExpectParts(error("\n# x\nleft_knee = LeftLeg\n"), "unknown BVH role", "m.map:3:1",
              "\"left_knee\"");
  ExpectParts(error("pelvis = Hips\npelvis = Root\n"), "BVH role given twice", "m.map:2:1",
              "first on line 1");
  ExpectParts(error("left_foot =  \n"), "no joint name for a BVH role", "m.map:1:2",
              "nothing after =");
}

// --- the CMU walks ----------------------------------------------------------------------

struct Range {
  double lo, hi;
};
Range RangeDeg(const std::vector<double>& v) {
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return {*lo / kDeg, *hi / kDeg};
}

void ExpectWalk(const GaitRecording& g, int frames) {
  ASSERT_EQ(g.size(), frames);
  EXPECT_EQ(g.format, "bvh");
  EXPECT_NEAR(g.sample_rate_hz, 1.0 / 0.0083333, 1e-9);
  EXPECT_NEAR(g.time.back(), (frames - 1) * 0.0083333, 1e-12);
  for (const auto* v :
       {&g.hip_flexion_left, &g.hip_flexion_right, &g.knee_angle_left, &g.knee_angle_right})
    for (const double a : *v) ASSERT_TRUE(std::isfinite(a) && std::abs(a) <= std::numbers::pi);
  for (const auto* knee : {&g.knee_angle_left, &g.knee_angle_right}) {
    const Range r = RangeDeg(*knee);
    EXPECT_GE(-r.lo, 50.0) << "knee flexion peak";  // knee_angle is minus flexion
    EXPECT_LE(-r.lo, 80.0) << "knee flexion peak";
    EXPECT_LT(r.hi, 0.0) << "the knee never hyperextends";
  }
  for (const auto* hip : {&g.hip_flexion_left, &g.hip_flexion_right}) {
    const Range r = RangeDeg(*hip);
    EXPECT_GE(r.lo, -30.0);
    EXPECT_LE(r.hi, 45.0);
    EXPECT_GT(r.hi - r.lo, 30.0) << "the thigh swings";
  }
}

// The time of the deepest knee flexion within [from, to) s.
double PeakFlexionTime(const GaitRecording& g, const std::vector<double>& knee, double from,
                       double to) {
  double best = 0.0, at = -1.0;
  for (int i = 0; i < g.size(); ++i)
    if (g.time[i] >= from && g.time[i] < to && knee[i] < best) best = knee[i], at = g.time[i];
  return at;
}

TEST(BvhCmu, Walk35_01) {
  const GaitRecording g = ReadGait(DataPath("cmu_35_01.bvh"));
  ExpectWalk(g, 358);
  // The knee peaks where data/gait/README.md's 3-D angles put them, each on its side.
  EXPECT_NEAR(PeakFlexionTime(g, g.knee_angle_left, 1.7, 2.4), 2.04, 0.02);
  EXPECT_NEAR(PeakFlexionTime(g, g.knee_angle_right, 2.3, 2.9), 2.61, 0.02);
  EXPECT_NEAR(PeakFlexionTime(g, g.knee_angle_right, 0.0, 0.7), 0.35, 0.02);
}

TEST(BvhCmu, Walk16_15) {
  const GaitRecording g = ReadGait(DataPath("cmu_16_15.bvh"));
  ExpectWalk(g, 471);
  EXPECT_NEAR(PeakFlexionTime(g, g.knee_angle_left, 0.5, 1.2), 0.83, 0.02);
  EXPECT_NEAR(PeakFlexionTime(g, g.knee_angle_right, 2.2, 2.9), 2.57, 0.02);
}

// ParseGait on the file's text is ReadGait; the file's mixed CRLF/LF endings, made all
// LF, read the same.
TEST(BvhCmu, ParseGaitAndLineEndings) {
  std::ifstream in(DataPath("cmu_35_01.bvh"), std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  const std::string text = s.str();
  ASSERT_NE(text.find("\r\n"), std::string::npos);
  ASSERT_NE(text.find("ROOT Hips\n"), std::string::npos);  // an LF-only line
  std::string lf = text;
  lf.erase(std::remove(lf.begin(), lf.end(), '\r'), lf.end());
  const GaitRecording a = ReadGait(DataPath("cmu_35_01.bvh"));
  const GaitRecording b = ParseGait(lf, "35_01.BVH");  // the extension in any case
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.knee_angle_left, b.knee_angle_left);
  EXPECT_EQ(a.hip_flexion_right, b.hip_flexion_right);
}

}  // namespace
}  // namespace bipedgen::runtime
