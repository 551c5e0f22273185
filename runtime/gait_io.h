// Reading recorded gaits: OpenSim coordinate files (.mot/.sto), CSV and BVH
// motion capture (runtime/bvh_reader.h). Angles are converted to radians at this
// edge; everything inside is SI.
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include <bipedgen/runtime/knee_convention.h>

namespace bipedgen::runtime {

enum class AngleUnit { kDegrees, kRadians };

// The columns the retargeting (eq. 1) needs, by name in the file. OpenSim's
// Gait2392 names by default: phi3 = hip_flexion, th4 = -knee_angle (docs/model.md).
struct GaitColumns {
  std::string hip_flexion_left = "hip_flexion_l";
  std::string hip_flexion_right = "hip_flexion_r";
  std::string knee_angle_left = "knee_angle_l";
  std::string knee_angle_right = "knee_angle_r";
};

// For BVH only: the joint playing each role of the decomposition into hip and
// knee angles (docs/gait-files.md). An empty name is looked up in the table of
// common skeletons' names (runtime/bvh_reader.cc); a role map file
// (--bvh-map, runtime/bvh_map.h) fills these for other skeletons.
struct BvhJointNames {
  std::string pelvis;
  std::string left_thigh, left_shank, left_foot;
  std::string right_thigh, right_shank, right_foot;
  std::string source;  // the role map they came from, for messages; empty: set in code
};

struct GaitReadOptions {
  GaitColumns columns;
  BvhJointNames bvh_joints;
  // For CSV only (a .mot/.sto file says it with inDegrees=yes|no): the unit of
  // the angle columns.
  AngleUnit csv_angle_unit = AngleUnit::kDegrees;
  // Which way the file's knee_angle counts flexion; detected from the walk by
  // default (runtime/knee_convention.h).
  KneeSign knee_sign = KneeSign::kDetect;
  // Shortest recording accepted: one gait cycle of human walking needs about a
  // second; below this many samples no full step can be detected.
  int min_samples = 30;
  double min_duration_s = 0.8;
};

// A recording: strictly increasing times and the four angles the retargeting
// needs, in radians, one entry per sample. The knee angles are in Gait2392's
// convention (negative in flexion) whatever the file's: `knee_convention` says
// what the file's was and how that was decided.
struct GaitRecording {
  std::string source;           // the path it was read from
  std::string format;           // "opensim", "csv" or "bvh"
  double sample_rate_hz = 0.0;  // mean rate: (n - 1) / (t_last - t_first)
  std::vector<double> time;     // [s]
  std::vector<double> hip_flexion_left, hip_flexion_right;  // [rad]
  std::vector<double> knee_angle_left, knee_angle_right;    // [rad], negative in flexion
  KneeConvention knee_convention;

  int size() const noexcept { return static_cast<int>(time.size()); }
  double duration() const noexcept { return time.empty() ? 0.0 : time.back() - time.front(); }
};

// Reads a recording, the format chosen by the extension (.mot/.sto: OpenSim,
// .csv: CSV with a header row whose first column is "time", .bvh: BVH motion
// capture, decomposed into the angles by runtime/bvh_reader.h). Throws
// bipedgen::InputError with file, line and column for: an unreadable or empty
// file, a missing "endheader", a missing column, a non-numeric field, NaN or
// inf, a truncated row (fewer fields than the header), time not strictly
// increasing, fewer samples or a shorter duration than the options require, an
// angle outside +-180 degrees, an unknown extension; and for BVH the errors
// runtime/bvh_reader.h lists.
GaitRecording ReadGait(const std::string& path, const GaitReadOptions& options = {});

// The same checks on a recording already in memory (ReadGait reads the file,
// then does this). `source` stands for the path: its extension picks the
// format and it names the input in messages and in GaitRecording::source.
GaitRecording ParseGait(std::string_view text, const std::string& source,
                        const GaitReadOptions& options = {});

}  // namespace bipedgen::runtime
