// The BVH reader (runtime/bvh_reader.h) through ParseGait/ReadGait: known angles
// from small hand-written skeletons (the sign of each angle, the channels' order,
// the up axis, the root's rotation), every error, the role map (runtime/bvh_map.h)
// and the two CMU walks in data/gait/.
#include "runtime/bvh_reader.h"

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

#include "model/input_error.h"
#include "runtime/bvh_map.h"
#include "runtime/gait_io.h"
#include "tests/support/temp_dir.h"

namespace bipedgen::runtime {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kTol = 1e-12;

std::string DataPath(const std::string& name) {
  return std::string(BIPEDGEN_SOURCE_DIR) + "/data/gait/" + name;
}

// --- a small skeleton ---------------------------------------------------------------
//
// Hips (6 channels), then LeftUpLeg > LeftLeg > LeftFoot > End Site and the same on
// the right (3 rotation channels each): 24 values a frame. Lines: 1 HIERARCHY, 2 ROOT,
// 6 JOINT LeftUpLeg, 8 its OFFSET, 9 its CHANNELS, 10 JOINT LeftLeg, 14 JOINT LeftFoot,
// 18 End Site, 25 JOINT RightUpLeg, 44 the root's }, 45 MOTION, 46 Frames:, 47 Frame
// Time:, rows from 48.

enum Joint { kHips, kLeftUpLeg, kLeftLeg, kLeftFoot, kRightUpLeg, kRightLeg, kRightFoot };

struct Layout {
  std::array<std::string, 7> names = {"Hips",       "LeftUpLeg", "LeftLeg",  "LeftFoot",
                                      "RightUpLeg", "RightLeg",  "RightFoot"};
  std::string rotations = "Zrotation Yrotation Xrotation";  // the order listed
  bool z_up = false;  // Y up, left +X, forward +Z; or Z up, left +Y, forward +X
};

// A rest-pose vector given as (lateral, up, forward) in the layout's axes.
std::string Offset(const Layout& l, double lateral, double up, double forward) {
  return l.z_up ? fmt::format("{} {} {}", forward, lateral, up)
                : fmt::format("{} {} {}", lateral, up, forward);
}

std::string Hierarchy(const Layout& l) {
  std::string s = "HIERARCHY\nROOT " + l.names[kHips] + "\n{\n\tOFFSET 0 0 0\n";
  s += "\tCHANNELS 6 Xposition Yposition Zposition " + l.rotations + "\n";
  for (const int side : {0, 1}) {
    const int first = side == 0 ? kLeftUpLeg : kRightUpLeg;
    const double lateral = side == 0 ? 1.0 : -1.0;
    const std::array<std::string, 3> offsets = {Offset(l, lateral, -1, 0), Offset(l, 0, -4, 0),
                                                Offset(l, 0, -4, 0)};
    for (int k = 0; k < 3; ++k) {
      const std::string tabs(k + 1, '\t');
      s += tabs + "JOINT " + l.names[first + k] + "\n" + tabs + "{\n";
      s += tabs + "\tOFFSET " + offsets[k] + "\n";
      s += tabs + "\tCHANNELS 3 " + l.rotations + "\n";
    }
    s += "\t\t\t\tEnd Site\n\t\t\t\t{\n\t\t\t\t\tOFFSET " + Offset(l, 0, 0, 1) + "\n\t\t\t\t}\n";
    s += "\t\t\t}\n\t\t}\n\t}\n";
  }
  return s + "}\n";
}

// Rotations of the joints, degrees about the layout's own lateral, up and forward
// axes: {lateral, up, forward}. Zero for joints not given.
using Pose = std::map<int, std::array<double, 3>>;

std::string Row(const Layout& l, const Pose& pose) {
  std::string row = "0 0 0";  // the root's position
  for (int j = kHips; j <= kRightFoot; ++j) {
    const auto it = pose.find(j);
    const std::array<double, 3> a = it == pose.end() ? std::array<double, 3>{} : it->second;
    // Lateral, up, forward are X, Y, Z for Y up; Y, Z, X for Z up.
    const std::array<double, 3> xyz = l.z_up ? std::array{a[2], a[0], a[1]} : a;
    for (std::size_t k = 0; k < l.rotations.size(); k += 10) {
      const char axis = l.rotations[k];  // "Xrotation " is 10 characters
      row += fmt::format(" {}", xyz[axis - 'X']);
    }
  }
  return row + "\n";
}

std::string Bvh(const Layout& l, const std::vector<Pose>& frames,
                const std::string& frame_time = "0.5") {
  std::string s = Hierarchy(l) + "MOTION\n" + fmt::format("Frames: {}\n", frames.size()) +
                  "Frame Time: " + frame_time + "\n";
  for (const Pose& p : frames) s += Row(l, p);
  return s;
}

GaitReadOptions Lenient() {
  GaitReadOptions o;
  o.min_samples = 2;
  o.min_duration_s = 0.0;
  return o;
}

GaitRecording Parse(const std::string& text, const GaitReadOptions& o = Lenient()) {
  return ParseGait(text, "walk.bvh", o);
}

InputError ExpectError(const std::string& text, const GaitReadOptions& o = Lenient(),
                       const std::string& source = "bad.bvh") {
  try {
    ParseGait(text, source, o);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return InputError({});
}

// The what exactly, the where exactly, the got containing `got`, a hint.
void ExpectParts(const InputError& e, const std::string& what, const std::string& where,
                 const std::string& got) {
  EXPECT_EQ(e.parts().what, what) << e.what();
  EXPECT_EQ(e.parts().where, where) << e.what();
  EXPECT_THAT(e.parts().got, HasSubstr(got)) << e.what();
  EXPECT_FALSE(e.parts().hint.empty()) << e.what();
  EXPECT_FALSE(e.parts().expected.empty()) << e.what();
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// Two frames: rest, and the left thigh flexed 30 deg with its knee flexed 45 deg and
// the right thigh extended 10 deg. A rotation about +lateral (left) turns a segment
// pointing down backwards, so flexion is a negative rotation about it.
const std::vector<Pose> kTwoFrames = {
    {},
    {{kLeftUpLeg, {-30, 0, 0}}, {kLeftLeg, {45, 0, 0}}, {kRightUpLeg, {10, 0, 0}}},
};

void ExpectTwoFramesAngles(const GaitRecording& g) {
  ASSERT_EQ(g.size(), 2);
  for (const auto* v :
       {&g.hip_flexion_left, &g.hip_flexion_right, &g.knee_angle_left, &g.knee_angle_right})
    EXPECT_NEAR((*v)[0], 0.0, kTol);
  EXPECT_NEAR(g.hip_flexion_left[1], 30 * kDeg, kTol);
  EXPECT_NEAR(g.knee_angle_left[1], -45 * kDeg, kTol);
  EXPECT_NEAR(g.hip_flexion_right[1], -10 * kDeg, kTol);
  EXPECT_NEAR(g.knee_angle_right[1], 0.0, kTol);
}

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

// --- malformed BVH ----------------------------------------------------------------------

const std::string kGood = Bvh(Layout{}, kTwoFrames);

TEST(BvhErrors, EmptyFile) {
  const InputError e = ExpectError(" \n\r\n");
  ExpectParts(e, "empty file", "bad.bvh", "2 blank lines");
  EXPECT_THAT(e.parts().expected, HasSubstr("HIERARCHY"));
}

TEST(BvhErrors, MissingHierarchy) {
  ExpectParts(ExpectError(Replace(kGood, "HIERARCHY", "Hierarchy")), "missing HIERARCHY",
              "bad.bvh:1:1", "\"Hierarchy\"");
  ExpectParts(ExpectError("HIERARCHY now\n"), "extra text after HIERARCHY", "bad.bvh:1:2",
              "\"now\"");
}

TEST(BvhErrors, MissingRoot) {
  ExpectParts(ExpectError("HIERARCHY\nJOINT Hips\n"), "missing ROOT", "bad.bvh:2:1", "\"JOINT\"");
  ExpectParts(ExpectError("HIERARCHY\n"), "missing ROOT", "bad.bvh:1", "end of file");
}

TEST(BvhErrors, MissingMotion) {
  const std::string hierarchy = kGood.substr(0, kGood.find("MOTION"));
  ExpectParts(ExpectError(hierarchy), "missing MOTION", "bad.bvh:44", "end of file");
  const InputError e = ExpectError(hierarchy + "ROOT Other\n");
  ExpectParts(e, "missing MOTION", "bad.bvh:45:1", "\"ROOT\"");
  EXPECT_THAT(e.parts().hint, HasSubstr("second ROOT"));
}

TEST(BvhErrors, JointWithoutName) {
  ExpectParts(ExpectError(Replace(kGood, "JOINT LeftLeg", "JOINT")), "joint without a name",
              "bad.bvh:10:2", "JOINT alone");
}

TEST(BvhErrors, HierarchyTooDeep) {
  std::string text = "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\n";
  for (int i = 0; i < 300; ++i) text += fmt::format("JOINT j{}\n{{\nOFFSET 0 -1 0\n", i);
  const InputError e = ExpectError(text);
  ExpectParts(e, "hierarchy too deep", fmt::format("bad.bvh:{}:1", 5 + 3 * 255),
              "\"j255\" at depth 257");
}

TEST(BvhErrors, TooManyJoints) {
  std::string text = "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\n";
  for (int i = 0; i < 10'000; ++i) text += fmt::format("JOINT j{} {{\nOFFSET 0 -1 0\n}}\n", i);
  ExpectParts(ExpectError(text), "too many joints", fmt::format("bad.bvh:{}:1", 5 + 3 * 9'999),
              "10001 joints at joint \"j9999\"");
}

TEST(BvhErrors, MissingBraces) {
  ExpectParts(ExpectError(Replace(kGood, "JOINT LeftLeg\n\t\t{\n", "JOINT LeftLeg\n")),
              "missing opening brace", "bad.bvh:11:1", "\"OFFSET\"");
  const std::string cut = Replace(kGood, "\t\t\t\t}\n\t\t\t}\n\t\t}\n\t}\n\tJOINT RightUpLeg",
                                  "\t\t\t\t}\n\tJOINT RightUpLeg");
  // Without three closing braces the right leg is read inside the left foot, and
  // MOTION comes before the left leg's blocks are closed.
  const InputError e = ExpectError(cut);
  ExpectParts(e, "missing closing brace", "bad.bvh:42:1", "\"MOTION\"");
  EXPECT_THAT(e.parts().expected, HasSubstr("closing joint LeftLeg (line 10)"));
  ExpectParts(ExpectError("HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\n"), "missing closing brace",
              "bad.bvh:4", "end of file");
}

TEST(BvhErrors, OffsetOrChannelsTwice) {
  ExpectParts(
      ExpectError(Replace(kGood, "\t\tOFFSET 1 -1 0\n", "\t\tOFFSET 1 -1 0\n\t\tOFFSET 1 -1 0\n")),
      "OFFSET given twice", "bad.bvh:9:1", "a second OFFSET");
  ExpectParts(
      ExpectError(Replace(kGood, "\t\tOFFSET 1 -1 0\n", "\t\tOFFSET 1 -1 0\n\t\tCHANNELS 0\n")),
      "CHANNELS given twice", "bad.bvh:10:1", "a second CHANNELS");
}

TEST(BvhErrors, MissingOffset) {
  ExpectParts(ExpectError(Replace(kGood, "\t\t\t\t\tOFFSET 0 0 1\n", "")), "missing OFFSET",
              "bad.bvh:20:1", "without one");
  ExpectParts(ExpectError(Replace(kGood, "\t\tOFFSET 1 -1 0\n", "")), "missing OFFSET",
              "bad.bvh:23:1", "without one");
}

TEST(BvhErrors, UnknownKeyword) {
  const InputError e =
      ExpectError(Replace(kGood, "\t\tCHANNELS 3 Zrotation Yrotation Xrotation\n\t\tJOINT LeftLeg",
                          "\t\tChannels 3 Zrotation Yrotation Xrotation\n\t\tJOINT LeftLeg"));
  ExpectParts(e, "unknown keyword in the hierarchy", "bad.bvh:9:1", "\"Channels\"");
  EXPECT_THAT(e.parts().hint, HasSubstr("write CHANNELS"));
  ExpectParts(ExpectError(Replace(kGood, "\t\t\t\t\tOFFSET 0 0 1\n", "\t\t\t\t\tJOINT Toe\n")),
              "unknown keyword in the hierarchy", "bad.bvh:20:1", "\"JOINT\"");
}

TEST(BvhErrors, WrongNumberOfOffsetValues) {
  ExpectParts(ExpectError(Replace(kGood, "OFFSET 1 -1 0", "OFFSET 1 -1")),
              "wrong number of OFFSET values", "bad.bvh:8:4", "2 numbers");
  ExpectParts(ExpectError(Replace(kGood, "OFFSET 1 -1 0", "OFFSET 1 -1 0 0")),
              "wrong number of OFFSET values", "bad.bvh:8:5", "4 numbers");
}

TEST(BvhErrors, OffsetOutOfRange) {
  ExpectParts(ExpectError(Replace(kGood, "OFFSET 1 -1 0", "OFFSET 1 -1e10 0")),
              "OFFSET out of range", "bad.bvh:8:3", "\"-1e10\"");
}

TEST(BvhErrors, BadNumbers) {
  const InputError text = ExpectError(Replace(kGood, "OFFSET 1 -1 0", "OFFSET 1 -1cm 0"));
  ExpectParts(text, "non-numeric value in the OFFSET of LeftUpLeg", "bad.bvh:8:3", "\"-1cm\"");
  ExpectParts(ExpectError(Replace(kGood, "OFFSET 1 -1 0", "OFFSET 1 nan 0")),
              "not a finite number in the OFFSET of LeftUpLeg", "bad.bvh:8:3", "\"nan\"");
  const std::string row1 = "\n0 0 0 0 0 0 0 0 -30";
  ExpectParts(ExpectError(Replace(kGood, row1, "\n0 0 0 0 0 1e999 0 0 -30")),
              "number out of range in channel 6 (Xrotation of Hips)", "bad.bvh:49:6", "\"1e999\"");
  ExpectParts(ExpectError(Replace(kGood, row1, "\n0 0 0 0 0 0 -inf 0 -30")),
              "not a finite number in channel 7 (Zrotation of LeftUpLeg)", "bad.bvh:49:7",
              "\"-inf\"");
  ExpectParts(ExpectError(Replace(kGood, row1, "\n0 0 0 0 0 0 0 0 -30,5")),
              "non-numeric value in channel 9 (Xrotation of LeftUpLeg)", "bad.bvh:49:9",
              "\"-30,5\"");
  ExpectParts(ExpectError(Replace(kGood, "Frame Time: 0.5", "Frame Time: 0.5s")),
              "non-numeric value in Frame Time", "bad.bvh:47:3", "\"0.5s\"");
  ExpectParts(ExpectError(Replace(kGood, "Frame Time: 0.5", "Frame Time: nan")),
              "not a finite number in Frame Time", "bad.bvh:47:3", "\"nan\"");
}

TEST(BvhErrors, BadChannels) {
  ExpectParts(
      ExpectError(Replace(kGood, "CHANNELS 3 Zrotation Yrotation Xrotation\n\t\tJOINT LeftLeg",
                          "CHANNELS 7 Zrotation Yrotation Xrotation\n\t\tJOINT LeftLeg")),
      "bad channel count", "bad.bvh:9:2", "\"7\"");
  ExpectParts(
      ExpectError(Replace(kGood, "CHANNELS 3 Zrotation Yrotation Xrotation\n\t\tJOINT LeftLeg",
                          "CHANNELS three\n\t\tJOINT LeftLeg")),
      "bad channel count", "bad.bvh:9:2", "\"three\"");
  ExpectParts(
      ExpectError(Replace(kGood, "CHANNELS 3 Zrotation Yrotation Xrotation\n\t\tJOINT LeftLeg",
                          "CHANNELS 3 Zrotation Yrotation\n\t\tJOINT LeftLeg")),
      "wrong number of channel names", "bad.bvh:9:5", "2 names");
  ExpectParts(
      ExpectError(Replace(kGood, "CHANNELS 3 Zrotation Yrotation Xrotation\n\t\tJOINT LeftLeg",
                          "CHANNELS 2 Zrotation Yrotation Xrotation\n\t\tJOINT LeftLeg")),
      "wrong number of channel names", "bad.bvh:9:5", "3 names");
  const InputError e =
      ExpectError(Replace(kGood, "CHANNELS 3 Zrotation Yrotation Xrotation\n\t\tJOINT LeftLeg",
                          "CHANNELS 3 Zrotation YRotation Xrotation\n\t\tJOINT LeftLeg"));
  ExpectParts(e, "unknown channel", "bad.bvh:9:4", "\"YRotation\"");
  EXPECT_THAT(e.parts().hint, HasSubstr("write Yrotation"));
  ExpectParts(
      ExpectError(Replace(kGood, "CHANNELS 3 Zrotation Yrotation Xrotation\n\t\tJOINT LeftLeg",
                          "CHANNELS 3 Zrotation Yrotation Wrotation\n\t\tJOINT LeftLeg")),
      "unknown channel", "bad.bvh:9:5", "\"Wrotation\"");
  ExpectParts(
      ExpectError(Replace(kGood, "CHANNELS 3 Zrotation Yrotation Xrotation\n\t\tJOINT LeftLeg",
                          "CHANNELS 3 Zrotation Yrotation Zrotation\n\t\tJOINT LeftLeg")),
      "channel listed twice", "bad.bvh:9:5", "\"Zrotation\" again");
}

TEST(BvhErrors, MissingFramesLine) {
  const InputError e = ExpectError(Replace(kGood, "Frames: 2", "Frames:2"));
  ExpectParts(e, "missing Frames line", "bad.bvh:46:1", "\"Frames:2\"");
  EXPECT_THAT(e.parts().hint, HasSubstr("space"));
  ExpectParts(ExpectError(kGood.substr(0, kGood.find("Frames:"))), "missing Frames line",
              "bad.bvh:45", "end of file");
}

TEST(BvhErrors, BadFrameCount) {
  ExpectParts(ExpectError(Replace(kGood, "Frames: 2", "Frames: -2")), "bad frame count",
              "bad.bvh:46:2", "\"-2\"");
  ExpectParts(ExpectError(Replace(kGood, "Frames: 2", "Frames: 2.0")), "bad frame count",
              "bad.bvh:46:2", "\"2.0\"");
  ExpectParts(ExpectError(Replace(kGood, "Frames: 2", "Frames: 99999999999")), "bad frame count",
              "bad.bvh:46:2", "\"99999999999\"");
  ExpectParts(ExpectError(Replace(kGood, "Frames: 2", "Frames: 2 frames")),
              "extra text after Frames: <count>", "bad.bvh:46:3", "\"frames\"");
}

TEST(BvhErrors, MissingFrameTimeLine) {
  ExpectParts(ExpectError(Replace(kGood, "Frame Time: 0.5", "FrameTime: 0.5")),
              "missing Frame Time line", "bad.bvh:47:1", "\"FrameTime: 0.5\"");
}

TEST(BvhErrors, FrameTimeNotPositive) {
  ExpectParts(ExpectError(Replace(kGood, "Frame Time: 0.5", "Frame Time: 0")),
              "frame time not positive", "bad.bvh:47:3", "\"0\"");
  ExpectParts(ExpectError(Replace(kGood, "Frame Time: 0.5", "Frame Time: -0.0083333")),
              "frame time not positive", "bad.bvh:47:3", "\"-0.0083333\"");
}

TEST(BvhErrors, WrongNumberOfChannelValues) {
  const std::string row = Row(Layout{}, kTwoFrames[1]);
  const std::string shorter = row.substr(0, row.rfind(' ')) + "\n";
  const InputError e = ExpectError(Replace(kGood, row, shorter));
  ExpectParts(e, "wrong number of channel values", "bad.bvh:49:24", "23 values, the last \"0\"");
  EXPECT_THAT(e.parts().hint, HasSubstr("channel 24 (Xrotation of RightFoot) onward"));
  ExpectParts(ExpectError(Replace(kGood, row, row.substr(0, row.size() - 1) + " 7\n")),
              "wrong number of channel values", "bad.bvh:49:25", "the first extra \"7\"");
  ExpectParts(ExpectError(Replace(kGood, "Frame Time: 0.5\n", "Frame Time: 0.5\n\n")),
              "wrong number of channel values", "bad.bvh:48:1", "a blank line");
}

TEST(BvhErrors, FrameCountDiffersFromRows) {
  ExpectParts(ExpectError(Replace(kGood, "Frames: 2", "Frames: 1")),
              "more frames than Frames: says", "bad.bvh:49", "2 rows after Frame Time:");
  ExpectParts(ExpectError(Replace(kGood, "Frames: 2", "Frames: 3")),
              "fewer frames than Frames: says", "bad.bvh:49", "2 rows after Frame Time:");
}

TEST(BvhErrors, RoleWithoutJointOrWithTwo) {
  Layout l;
  l.names[kLeftLeg] = "LeftCalfMuscle";
  const InputError e = ExpectError(Bvh(l, kTwoFrames));
  ExpectParts(e, "no joint for role left_shank", "bad.bvh", "Hips, LeftUpLeg, LeftCalfMuscle");
  EXPECT_THAT(e.parts().hint, HasSubstr("LeftLeg, LeftShin"));
  l.names[kLeftLeg] = "LeftLeg";
  l.names[kLeftFoot] = "L_Ankle";
  l.names[kRightFoot] = "LeftFoot";
  ExpectParts(ExpectError(Bvh(l, kTwoFrames)), "two joints for role left_foot", "bad.bvh:33:2",
              "\"L_Ankle\" (line 14) and \"LeftFoot\" (line 33)");
}

TEST(BvhErrors, RolesOutOfChainOrder) {
  Layout l;
  l.names[kLeftLeg] = "LeftFoot";
  l.names[kLeftFoot] = "LeftLeg";
  ExpectParts(ExpectError(Bvh(l, kTwoFrames)),
              "the left_foot joint is not below the left_shank joint", "bad.bvh:10:2",
              "its parent \"LeftUpLeg\"");
  GaitReadOptions o = Lenient();
  o.bvh_joints.right_thigh = "LeftLeg";
  o.bvh_joints.right_shank = "LeftFoot";
  o.bvh_joints.right_foot = "RightFoot";  // not below LeftFoot
  ExpectParts(ExpectError(kGood, o), "the right_foot joint is not below the right_shank joint",
              "bad.bvh:33:2", "its parent \"RightLeg\"");
  o.bvh_joints.right_foot = "LeftFoot";
  o.bvh_joints.right_shank = "LeftLeg";
  o.bvh_joints.right_thigh = "LeftUpLeg";
  o.bvh_joints.left_thigh = "Hips";
  ExpectParts(ExpectError(kGood, o), "the left_thigh joint is not below the pelvis joint",
              "bad.bvh:2:2", "the root");
}

TEST(BvhErrors, LegsSharingAJoint) {
  GaitReadOptions o = Lenient();
  o.bvh_joints.left_thigh = "LeftUpLeg";
  o.bvh_joints.right_thigh = "LeftUpLeg";
  o.bvh_joints.right_shank = "LeftLeg";
  o.bvh_joints.right_foot = "LeftFoot";
  ExpectParts(ExpectError(kGood, o), "the left and right legs share a joint", "bad.bvh:6:2",
              "left_thigh \"LeftUpLeg\", right_thigh \"LeftUpLeg\"");
}

TEST(BvhErrors, ZeroLengthSegment) {
  ExpectParts(ExpectError(Replace(kGood, "OFFSET 0 -4 0", "OFFSET 0 0 0")),
              "zero-length thigh segment", "bad.bvh:10:2", "(0, 0, 0)");
  std::string text = kGood;  // the second OFFSET 0 -4 0 is the left foot's (line 16)
  text.replace(text.find("OFFSET 0 -4 0", text.find("OFFSET 0 -4 0") + 1), 13, "OFFSET 0 0 0");
  ExpectParts(ExpectError(text), "zero-length shank segment", "bad.bvh:14:2", "(0, 0, 0)");
}

TEST(BvhErrors, RestPoseNotUpright) {
  // Both legs along the diagonal of the axes: none of them is the vertical.
  std::string text = kGood;
  for (std::size_t at = text.find("OFFSET 0 -4 0"); at != std::string::npos;
       at = text.find("OFFSET 0 -4 0"))
    text.replace(at, 13, "OFFSET 4 -4 4");
  ExpectParts(ExpectError(text), "no vertical axis in the rest pose", "bad.bvh", "(16, -16, 16)");
}

TEST(BvhErrors, ThighsNotSideBySide) {
  std::string text = Replace(kGood, "OFFSET 1 -1 0", "OFFSET 0 -1 0");
  text = Replace(text, "OFFSET -1 -1 0", "OFFSET 0 -2 0");
  ExpectParts(ExpectError(text), "the thighs are not side by side", "bad.bvh:6:2",
              "(0, 1, 0), up Y");
}

// The length checks of every format apply (runtime/gait_io.cc).
TEST(BvhErrors, TooFewFramesOrTooShort) {
  ExpectParts(ExpectError(kGood, GaitReadOptions{}), "too few samples", "bad.bvh", "2 samples");
  GaitReadOptions o;
  o.min_samples = 2;
  ExpectParts(ExpectError(kGood, o), "recording too short", "bad.bvh", "0.5 s");
  // 2 * 1e308 is beyond a double: the last time is infinite.
  ExpectParts(ExpectError(Bvh(Layout{}, {{}, {}, {}}, "1e308")), "time span out of range",
              "bad.bvh", "3 samples");
}

TEST(BvhErrors, ReadGaitOnAMissingBvh) {
  try {
    ReadGait("/nonexistent/walk.bvh");
    ADD_FAILURE() << "read a missing file";
  } catch (const InputError& e) {
    ExpectParts(e, "file not found", "/nonexistent/walk.bvh", "no such file");
  }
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
