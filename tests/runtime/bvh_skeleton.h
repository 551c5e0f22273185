// The BVH reader's tests' small skeleton (bvh_reader_test.cc, bvh_errors_test.cc):
// a hand-written hierarchy whose angles are known, rows of poses, and the checks
// of a parse that must fail.
#pragma once

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include <bipedgen/model/input_error.h>
#include <bipedgen/runtime/gait_io.h>

namespace bipedgen::runtime::bvh_test {

using ::testing::HasSubstr;

inline constexpr double kDeg = std::numbers::pi / 180.0;
inline constexpr double kTol = 1e-12;

inline std::string DataPath(const std::string& name) {
  return std::string(BIPEDGEN_SOURCE_DIR) + "/data/gait/" + name;
}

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
inline std::string Offset(const Layout& l, double lateral, double up, double forward) {
  return l.z_up ? fmt::format("{} {} {}", forward, lateral, up)
                : fmt::format("{} {} {}", lateral, up, forward);
}

inline std::string Hierarchy(const Layout& l) {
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

inline std::string Row(const Layout& l, const Pose& pose) {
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

inline std::string Bvh(const Layout& l, const std::vector<Pose>& frames,
                const std::string& frame_time = "0.5") {
  std::string s = Hierarchy(l) + "MOTION\n" + fmt::format("Frames: {}\n", frames.size()) +
                  "Frame Time: " + frame_time + "\n";
  for (const Pose& p : frames) s += Row(l, p);
  return s;
}

inline GaitReadOptions Lenient() {
  GaitReadOptions o;
  o.min_samples = 2;
  o.min_duration_s = 0.0;
  return o;
}

inline GaitRecording Parse(const std::string& text, const GaitReadOptions& o = Lenient()) {
  return ParseGait(text, "walk.bvh", o);
}

inline InputError ExpectError(const std::string& text, const GaitReadOptions& o = Lenient(),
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
inline void ExpectParts(const InputError& e, const std::string& what, const std::string& where,
                 const std::string& got) {
  EXPECT_EQ(e.parts().what, what) << e.what();
  EXPECT_EQ(e.parts().where, where) << e.what();
  EXPECT_THAT(e.parts().got, HasSubstr(got)) << e.what();
  EXPECT_FALSE(e.parts().hint.empty()) << e.what();
  EXPECT_FALSE(e.parts().expected.empty()) << e.what();
}

inline std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// Two frames: rest, and the left thigh flexed 30 deg with its knee flexed 45 deg and
// the right thigh extended 10 deg. A rotation about +lateral (left) turns a segment
// pointing down backwards, so flexion is a negative rotation about it.
inline const std::vector<Pose> kTwoFrames = {
    {},
    {{kLeftUpLeg, {-30, 0, 0}}, {kLeftLeg, {45, 0, 0}}, {kRightUpLeg, {10, 0, 0}}},
};

inline void ExpectTwoFramesAngles(const GaitRecording& g) {
  ASSERT_EQ(g.size(), 2);
  for (const auto* v :
       {&g.hip_flexion_left, &g.hip_flexion_right, &g.knee_angle_left, &g.knee_angle_right})
    EXPECT_NEAR((*v)[0], 0.0, kTol);
  EXPECT_NEAR(g.hip_flexion_left[1], 30 * kDeg, kTol);
  EXPECT_NEAR(g.knee_angle_left[1], -45 * kDeg, kTol);
  EXPECT_NEAR(g.hip_flexion_right[1], -10 * kDeg, kTol);
  EXPECT_NEAR(g.knee_angle_right[1], 0.0, kTol);
}

}  // namespace bipedgen::runtime::bvh_test
