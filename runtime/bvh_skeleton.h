// Reading a BVH file's text (Biovision hierarchy): the skeleton's joints with
// their offsets and channels and the MOTION header, then the frames' rows of
// channel values, every statement and number checked. runtime/bvh_reader.h
// turns the rows into the hip and knee angles of a GaitRecording.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace bipedgen::runtime {

struct BvhChannel {
  bool rotation = false;
  int axis = 0;  // 0: X, 1: Y, 2: Z
};
// "Xposition" ... "Zrotation".
std::string_view BvhChannelName(const BvhChannel& c);

struct BvhJoint {
  std::string name;
  int parent = -1;
  std::size_t line = 0;  // 0-based index of its ROOT or JOINT line
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<BvhChannel> channels;
  std::size_t first_channel = 0;  // its first value's index in a frame's row
};

struct BvhSkeleton {
  std::vector<std::string_view> lines;  // views into the text, which must outlive this
  std::vector<BvhJoint> joints;         // in file order: a parent before its children
  std::size_t channel_count = 0;        // values a frame's row holds
  std::int64_t frames = 0;              // as Frames: says
  std::size_t frames_line = 0;
  double frame_time = 0.0;              // [s]
  std::size_t first_row = 0;            // the line of the first frame
};

// The hierarchy and the MOTION header. Throws bipedgen::InputError with
// path:line:column (column: the token's 1-based index in its line) for the
// hierarchy's and header's faults that ParseBvhAngles lists (bvh_reader.h).
BvhSkeleton ReadBvhSkeleton(std::string_view text, const std::string& path);

// Calls frame(index, values) for each row in order, values holding one number
// per channel. Throws InputError (path:line:column, column the field's index)
// for a row of another width, a bad number, or a row count other than Frames:'s.
void ReadBvhFrames(const BvhSkeleton& skeleton, const std::string& path,
                   const std::function<void(std::size_t frame, const std::vector<double>& values)>& frame);

// "path:line" and "path:line:column" for 0-based line and column.
std::string BvhWhere(const std::string& path, std::size_t line);
std::string BvhWhere(const std::string& path, std::size_t line, std::size_t column);

}  // namespace bipedgen::runtime
