// The BVH reader (runtime/bvh_reader.h) on malformed files: every error, with
// what, where, what it got and a hint.
#include <gtest/gtest.h>

#include <string>

#include <bipedgen/model/input_error.h>
#include <bipedgen/runtime/bvh_reader.h>
#include <bipedgen/runtime/gait_io.h>
#include "tests/runtime/bvh_skeleton.h"

namespace bipedgen::runtime {
namespace {

using namespace bvh_test;  // NOLINT(google-build-using-namespace): the tests' own skeleton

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

}  // namespace
}  // namespace bipedgen::runtime
