#include "runtime/bvh_reader.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "model/input_error.h"
#include "runtime/gait_text.h"

namespace bipedgen::runtime {
namespace {

using gait_text::EqualsIgnoringCase;
using gait_text::IsBlank;
using gait_text::NumberStatus;
using gait_text::ParseNumber;
using gait_text::Quote;
using gait_text::SplitLines;
using gait_text::SplitWhitespace;

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Tokens = std::vector<std::string_view>;

// Bounds that no motion-capture skeleton or take comes near (CMU's has 31 joints and
// a depth of 10; a full facial rig a few hundred joints; 10^7 frames are a day at
// 120 Hz): beyond them the file is corrupt, and the recursion and memory stay bounded.
constexpr int kMaxDepth = 256;
constexpr std::size_t kMaxJoints = 10'000;
constexpr std::int64_t kMaxFrames = 10'000'000;
// Any skeleton's unit (mm, cm, inch, CMU's 1/0.45 inch) keeps offsets far below
// this; the bound keeps sums of offsets finite.
constexpr double kMaxOffset = 1e9;
constexpr std::size_t kMaxNameListChars = 80;
constexpr double kDegToRad = std::numbers::pi / 180.0;
// The legs at rest point down within 45 degrees of one of the axes.
constexpr double kUprightShare = 0.7071;
// The thighs side by side: their join at least this far off the vertical (sin 0.06 deg).
constexpr double kMinLateralShare = 1e-3;

struct Channel {
  bool rotation = false;
  int axis = 0;  // 0: X, 1: Y, 2: Z
};

constexpr std::array<std::string_view, 6> kChannelNames = {"Xposition", "Yposition", "Zposition",
                                                           "Xrotation", "Yrotation", "Zrotation"};

std::string_view ChannelName(const Channel& c) {
  return kChannelNames[(c.rotation ? 3 : 0) + c.axis];
}

struct Joint {
  std::string name;
  int parent = -1;
  std::size_t line = 0;  // 0-based index of its ROOT or JOINT line
  Vector3d offset = Vector3d::Zero();
  std::vector<Channel> channels;
  std::size_t first_channel = 0;  // its first value's index in a frame's row
};

// The roles of the decomposition, in the order of BvhJointNames; sides 0 left, 1 right.
enum Role { kPelvis, kLeftThigh, kLeftShank, kLeftFoot, kRightThigh, kRightShank, kRightFoot };
constexpr int kRoles = 7;
constexpr std::array<const char*, kRoles> kRoleKeys = {
    "pelvis", "left_thigh", "left_shank", "left_foot", "right_thigh", "right_shank", "right_foot"};

// The common skeletons' joint names for each role (docs/gait-files.md keeps the same
// table): CMU and Mixamo (LeftUpLeg, LeftLeg, LeftFoot), 3ds Max Biped and others
// (LeftThigh, LeftShin), SMPL-style exports (L_Hip, L_Knee, L_Ankle), DAZ/Poser
// (hip, lThigh, lShin, lFoot). Compared case-insensitively with the name after its
// namespace prefix ("mixamorig:LeftUpLeg" is LeftUpLeg).
constexpr std::array<std::array<std::string_view, 8>, kRoles> kCommonNames = {{
    {"Hips", "Pelvis", "Hip"},
    {"LeftUpLeg", "LeftThigh", "LeftUpperLeg", "LeftHip", "L_Hip", "L_Thigh", "lThigh"},
    {"LeftLeg", "LeftShin", "LeftLowerLeg", "LeftKnee", "L_Knee", "L_Shin", "L_Calf", "lShin"},
    {"LeftFoot", "LeftAnkle", "L_Ankle", "L_Foot", "lFoot"},
    {"RightUpLeg", "RightThigh", "RightUpperLeg", "RightHip", "R_Hip", "R_Thigh", "rThigh"},
    {"RightLeg", "RightShin", "RightLowerLeg", "RightKnee", "R_Knee", "R_Shin", "R_Calf", "rShin"},
    {"RightFoot", "RightAnkle", "R_Ankle", "R_Foot", "rFoot"},
}};

const std::string& GivenName(const BvhJointNames& n, int role) {
  const std::array<const std::string*, kRoles> names = {
      &n.pelvis,      &n.left_thigh,  &n.left_shank, &n.left_foot,
      &n.right_thigh, &n.right_shank, &n.right_foot};
  return *names[role];
}

std::string CommonNamesList(int role) {
  std::string list;
  for (const std::string_view name : kCommonNames[role]) {
    if (name.empty()) break;
    if (!list.empty()) list += ", ";
    list += name;
  }
  return list;
}

bool IsCommonName(std::string_view joint, int role) {
  const std::size_t colon = joint.rfind(':');
  if (colon != std::string_view::npos) joint.remove_prefix(colon + 1);
  for (const std::string_view name : kCommonNames[role])
    if (!name.empty() && EqualsIgnoringCase(joint, name)) return true;
  return false;
}

// Into (-pi, pi], the range every gait reader promises (fuzz/gait_check.h).
double Wrap(double a) {
  double w = std::remainder(a, 2.0 * std::numbers::pi);
  if (w <= -std::numbers::pi) w += 2.0 * std::numbers::pi;
  return w;
}

// The sagittal angle of a segment's direction from the pelvis's down, positive
// towards its forward.
double SagittalAngle(const Vector3d& segment, const Vector3d& up, const Vector3d& forward) {
  return std::atan2(segment.dot(forward), -segment.dot(up));
}

class BvhParser {
 public:
  BvhParser(std::string_view text, const std::string& path, const BvhJointNames& names)
      : text_(text), path_(path), names_(names) {}

  GaitRecording Parse() {
    lines_ = SplitLines(text_);
    ReadHierarchy();
    ReadMotionHeader();
    FindRoles();
    CheckChains();
    FindRestFrame();
    return ReadFrames();
  }

 private:
  [[noreturn]] void Fail(InputError::Parts parts) const { throw InputError(std::move(parts)); }

  std::string Where(std::size_t line) const { return fmt::format("{}:{}", path_, line + 1); }
  std::string Where(std::size_t line, std::size_t column) const {
    return fmt::format("{}:{}:{}", path_, line + 1, column + 1);
  }

  // --- statements: one a line, its first token the keyword -----------------------

  // The next non-blank line's tokens, or nullopt at the end of the file.
  std::optional<Tokens> NextStatement() {
    while (next_ < lines_.size() && IsBlank(lines_[next_])) ++next_;
    if (next_ == lines_.size()) return std::nullopt;
    line_ = next_++;
    return SplitWhitespace(lines_[line_]);
  }

  // Where the text ends, for errors about what is missing there.
  std::size_t LastLine() const { return lines_.empty() ? 0 : lines_.size() - 1; }

  void ExpectNoMore(const Tokens& t, std::size_t count, std::string_view keyword) const {
    if (t.size() <= count) return;
    Fail({.what = fmt::format("extra text after {}", keyword),
          .where = Where(line_, count),
          .expected = fmt::format("{} on a line of its own", keyword),
          .got = Quote(t[count]),
          .hint = "BVH has one statement a line: HIERARCHY, ROOT or JOINT with a name, OFFSET, "
                  "CHANNELS, End Site, a brace, MOTION, Frames:, Frame Time:"});
  }

  // --- HIERARCHY ------------------------------------------------------------------

  void ReadHierarchy() {
    auto t = NextStatement();
    if (!t || (*t)[0] != "HIERARCHY") {
      Fail({.what = "missing HIERARCHY",
            .where = t ? Where(line_, 0) : Where(LastLine()),
            .expected = "a first line HIERARCHY",
            .got = t ? Quote((*t)[0]) : std::string("end of file"),
            .hint = t && EqualsIgnoringCase((*t)[0], "HIERARCHY")
                        ? "BVH keywords are case-sensitive: write HIERARCHY"
                        : "a BVH file starts with HIERARCHY, then the skeleton from ROOT"});
    }
    ExpectNoMore(*t, 1, "HIERARCHY");
    t = NextStatement();
    if (!t || (*t)[0] != "ROOT") {
      Fail({.what = "missing ROOT",
            .where = t ? Where(line_, 0) : Where(LastLine()),
            .expected = "ROOT and the root joint's name after HIERARCHY",
            .got = t ? Quote((*t)[0]) : std::string("end of file"),
            .hint = "the skeleton starts with ROOT <name>, then its { OFFSET CHANNELS ... }"});
    }
    ReadJoint(*t, -1, 1);
    t = NextStatement();
    if (!t || (*t)[0] != "MOTION") {
      const bool root = t && (*t)[0] == "ROOT";
      Fail({.what = "missing MOTION",
            .where = t ? Where(line_, 0) : Where(LastLine()),
            .expected = "MOTION after the root joint's closing }",
            .got = t ? Quote((*t)[0]) : std::string("end of file"),
            .hint = root
                        ? "one skeleton a file is read: a second ROOT is not supported"
                        : "the frames follow the hierarchy under MOTION, Frames: and Frame Time:"});
    }
    ExpectNoMore(*t, 1, "MOTION");
  }

  // ROOT or JOINT <name> [{], then its body up to the closing brace.
  void ReadJoint(const Tokens& header, int parent, int depth) {
    const std::string_view keyword = header[0];
    const bool open = header.size() > 1 && header.back() == "{";
    std::string name;
    for (std::size_t k = 1; k + (open ? 1 : 0) < header.size(); ++k) {
      if (!name.empty()) name += ' ';
      name += header[k];  // a name with spaces, as some exporters write them
    }
    if (name.empty()) {
      Fail({.what = "joint without a name",
            .where = Where(line_, 1),
            .expected = fmt::format("{} and the joint's name", keyword),
            .got = fmt::format("{} alone", keyword),
            .hint = "the roles are found by the joints' names, e.g. JOINT LeftUpLeg"});
    }
    if (depth > kMaxDepth || joints_.size() == kMaxJoints) {
      Fail({.what = depth > kMaxDepth ? "hierarchy too deep" : "too many joints",
            .where = Where(line_, 0),
            .expected = depth > kMaxDepth ? fmt::format("joints nested at most {} deep", kMaxDepth)
                                          : fmt::format("at most {} joints", kMaxJoints),
            .got = depth > kMaxDepth
                       ? fmt::format("joint {} at depth {}", Quote(name), depth)
                       : fmt::format("{} joints at joint {}", joints_.size() + 1, Quote(name)),
            .hint = "no motion-capture skeleton comes near this: the file is corrupt, or "
                    "closing braces are missing"});
    }
    const int index = static_cast<int>(joints_.size());
    Joint joint;
    joint.name = name;
    joint.parent = parent;
    joint.line = line_;
    joints_.push_back(std::move(joint));
    if (!open) ExpectOpeningBrace(fmt::format("joint {}", name));

    bool has_offset = false, has_channels = false;
    while (true) {
      auto t = NextStatement();
      if (!t || (*t)[0] == "MOTION" || (*t)[0] == "ROOT")
        FailUnclosed(t, fmt::format("joint {}", name), joints_[index].line);
      const std::string_view key = (*t)[0];
      if (key == "OFFSET") {
        if (has_offset) FailTwice("OFFSET", name);
        joints_[index].offset = ReadOffset(*t, name);
        has_offset = true;
      } else if (key == "CHANNELS") {
        if (has_channels) FailTwice("CHANNELS", name);
        ReadChannels(*t, index);
        has_channels = true;
      } else if (key == "JOINT") {
        ReadJoint(*t, index, depth + 1);
      } else if (key == "End" && t->size() > 1 && (*t)[1] == "Site") {
        ReadEndSite(*t, name, depth + 1);
      } else if (key == "}") {
        ExpectNoMore(*t, 1, "}");
        if (!has_offset) FailNoOffset(name, joints_[index].line);
        return;
      } else {
        FailUnknownKeyword(key, "OFFSET, CHANNELS, JOINT, End Site or }");
      }
    }
  }

  // End Site [{], its OFFSET and }: where the last segment ends; no channels.
  void ReadEndSite(const Tokens& header, const std::string& parent_name, int depth) {
    const bool open = header.size() > 2 && header[2] == "{";
    ExpectNoMore(header, open ? 3 : 2, "End Site");
    const std::string label = fmt::format("the End Site of {}", parent_name);
    if (depth > kMaxDepth) {
      Fail({.what = "hierarchy too deep",
            .where = Where(line_, 0),
            .expected = fmt::format("joints nested at most {} deep", kMaxDepth),
            .got = fmt::format("{} at depth {}", label, depth),
            .hint = "no motion-capture skeleton comes near this: the file is corrupt, or "
                    "closing braces are missing"});
    }
    const std::size_t header_line = line_;
    if (!open) ExpectOpeningBrace(label);
    bool has_offset = false;
    while (true) {
      auto t = NextStatement();
      if (!t || (*t)[0] == "MOTION" || (*t)[0] == "ROOT") FailUnclosed(t, label, header_line);
      if ((*t)[0] == "OFFSET") {
        if (has_offset) FailTwice("OFFSET", label);
        ReadOffset(*t, label);  // checked, not needed: no role ends at an End Site
        has_offset = true;
      } else if ((*t)[0] == "}") {
        ExpectNoMore(*t, 1, "}");
        if (!has_offset) FailNoOffset(label, header_line);
        return;
      } else {
        FailUnknownKeyword((*t)[0], "OFFSET or } in an End Site");
      }
    }
  }

  void ExpectOpeningBrace(const std::string& label) {
    auto t = NextStatement();
    if (t && (*t)[0] == "{") {
      ExpectNoMore(*t, 1, "{");
      return;
    }
    Fail({.what = "missing opening brace",
          .where = t ? Where(line_, 0) : Where(LastLine()),
          .expected = fmt::format("{{ opening {}", label),
          .got = t ? Quote((*t)[0]) : std::string("end of file"),
          .hint = "each ROOT, JOINT and End Site is followed by { ... }"});
  }

  [[noreturn]] void FailUnclosed(const std::optional<Tokens>& t, const std::string& label,
                                 std::size_t header_line) const {
    Fail({.what = "missing closing brace",
          .where = t ? Where(line_, 0) : Where(LastLine()),
          .expected = fmt::format("}} closing {} (line {})", label, header_line + 1),
          .got = t ? Quote((*t)[0]) : std::string("end of file"),
          .hint = "every { needs its }; the file may have been cut off"});
  }

  [[noreturn]] void FailTwice(std::string_view keyword, const std::string& label) const {
    Fail({.what = fmt::format("{} given twice", keyword),
          .where = Where(line_, 0),
          .expected = fmt::format("one {} for {}", keyword, label),
          .got = fmt::format("a second {}", keyword),
          .hint = "a closing } may be missing before it, or lines were repeated"});
  }

  [[noreturn]] void FailNoOffset(const std::string& label, std::size_t header_line) const {
    Fail({.what = "missing OFFSET",
          .where = Where(line_, 0),
          .expected = fmt::format("an OFFSET x y z for {} (line {})", label, header_line + 1),
          .got = "its closing } without one",
          .hint = "every joint and End Site gives its position in its parent as OFFSET x y z"});
  }

  [[noreturn]] void FailUnknownKeyword(std::string_view key, std::string_view expected) const {
    std::string hint = "the hierarchy holds ROOT, JOINT and End Site blocks of OFFSET and CHANNELS";
    for (const std::string_view k : {"OFFSET", "CHANNELS", "JOINT", "End", "ROOT", "MOTION"})
      if (key != k && EqualsIgnoringCase(key, k))
        hint = fmt::format("BVH keywords are case-sensitive: write {}", k);
    Fail({.what = "unknown keyword in the hierarchy",
          .where = Where(line_, 0),
          .expected = std::string(expected),
          .got = Quote(key),
          .hint = hint});
  }

  Vector3d ReadOffset(const Tokens& t, const std::string& label) const {
    if (t.size() != 4) {
      Fail({.what = "wrong number of OFFSET values",
            .where = Where(line_, std::min<std::size_t>(t.size(), 4)),
            .expected = fmt::format("OFFSET and 3 numbers (x y z) for {}", label),
            .got = fmt::format("{} number{}", t.size() - 1, t.size() == 2 ? "" : "s"),
            .hint = "an OFFSET is the joint's position in its parent, three coordinates"});
    }
    Vector3d offset;
    for (int k = 0; k < 3; ++k) {
      offset[k] = ReadNumber(t[k + 1], line_, k + 1,
                             [&] { return fmt::format("the OFFSET of {}", label); });
      if (std::abs(offset[k]) > kMaxOffset) {
        Fail({.what = "OFFSET out of range",
              .where = Where(line_, k + 1),
              .expected = fmt::format("coordinates within +-{:g} for {}", kMaxOffset, label),
              .got = Quote(t[k + 1]),
              .hint = "no skeleton's unit makes a bone this long: the offset is corrupt"});
      }
    }
    return offset;
  }

  void ReadChannels(const Tokens& t, int joint) {
    const std::string& name = joints_[joint].name;
    std::int64_t count = -1;
    if (t.size() < 2 || !ParseCount(t[1], count) || count > 6) {
      Fail({.what = "bad channel count",
            .where = Where(line_, 1),
            .expected = fmt::format("CHANNELS and a count from 0 to 6 for joint {}", name),
            .got = t.size() < 2 ? std::string("CHANNELS alone") : Quote(t[1]),
            .hint = "the count is followed by that many of Xposition Yposition Zposition "
                    "Xrotation Yrotation Zrotation, each at most once"});
    }
    if (t.size() != static_cast<std::size_t>(count) + 2) {
      const bool fewer = t.size() < static_cast<std::size_t>(count) + 2;
      Fail({.what = "wrong number of channel names",
            .where = Where(line_, fewer ? t.size() : static_cast<std::size_t>(count) + 2),
            .expected = fmt::format("{} channel names, as CHANNELS {} says, for joint {}", count,
                                    count, name),
            .got = fmt::format("{} names", t.size() - 2),
            .hint = "the count and the names listed after it must agree"});
    }
    Joint& j = joints_[joint];
    for (std::size_t k = 2; k < t.size(); ++k) {
      const auto* found = std::find(kChannelNames.begin(), kChannelNames.end(), t[k]);
      if (found == kChannelNames.end()) {
        std::string hint =
            "a channel is Xposition, Yposition, Zposition, Xrotation, Yrotation or "
            "Zrotation";
        for (const std::string_view c : kChannelNames)
          if (EqualsIgnoringCase(t[k], c))
            hint = fmt::format("channel names are case-sensitive: write {}", c);
        Fail({.what = "unknown channel",
              .where = Where(line_, k),
              .expected = "Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation",
              .got = Quote(t[k]),
              .hint = hint});
      }
      const int index = static_cast<int>(found - kChannelNames.begin());
      const Channel c{.rotation = index >= 3, .axis = index % 3};
      for (const Channel& before : j.channels) {
        if (before.rotation == c.rotation && before.axis == c.axis) {
          Fail({.what = "channel listed twice",
                .where = Where(line_, k),
                .expected = fmt::format("each channel at most once for joint {}", name),
                .got = fmt::format("{} again", Quote(t[k])),
                .hint = "a joint has at most one channel of each kind"});
        }
      }
      j.channels.push_back(c);
    }
    j.first_channel = channel_count_;
    channel_count_ += j.channels.size();
  }

  // --- numbers --------------------------------------------------------------------

  // A whole token of decimal digits: a count (of channels or frames).
  static bool ParseCount(std::string_view s, std::int64_t& value) {
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    return ec == std::errc() && ptr == s.data() + s.size() && value >= 0;
  }

  // `place()` names the number in messages; it is called only for one that is bad,
  // so that the rows' thousands of good numbers cost no formatting.
  template <class Place>
  double ReadNumber(std::string_view field, std::size_t line, std::size_t column,
                    const Place& place) const {
    double value = 0.0;
    switch (ParseNumber(field, value)) {
      case NumberStatus::kOk:
        return value;
      case NumberStatus::kNotNumber:
        Fail({.what = fmt::format("non-numeric value in {}", place()),
              .where = Where(line, column),
              .expected = "a decimal number such as -12.5 or 1.25e-3",
              .got = Quote(field),
              .hint = field.find(',') != std::string_view::npos
                          ? "write a decimal point, not a comma"
                          : "the whole field must be one decimal number, without units or text"});
      case NumberStatus::kNotFinite:
        Fail({.what = fmt::format("not a finite number in {}", place()),
              .where = Where(line, column),
              .expected = "a finite decimal number",
              .got = Quote(field),
              .hint = "gaps (marker dropouts) must be filled, e.g. interpolated, before reading; "
                      "no frame is skipped"});
      case NumberStatus::kOutOfRange:
        Fail({.what = fmt::format("number out of range in {}", place()),
              .where = Where(line, column),
              .expected = "a number a double can hold",
              .got = Quote(field),
              .hint = "the value is corrupt"});
    }
    return value;  // unreachable: every status is handled above
  }

  // --- MOTION ---------------------------------------------------------------------

  void ReadMotionHeader() {
    auto t = NextStatement();
    if (!t || (*t)[0] != "Frames:") {
      std::string hint = "MOTION is followed by Frames: <count> and Frame Time: <seconds>";
      if (t && (*t)[0].starts_with("Frames:")) hint = "put a space between Frames: and the count";
      if (t && (*t)[0] == "Frames") hint = "write Frames: with its colon";
      Fail({.what = "missing Frames line",
            .where = t ? Where(line_, 0) : Where(LastLine()),
            .expected = "a line Frames: <count> after MOTION",
            .got = t ? Quote((*t)[0]) : std::string("end of file"),
            .hint = hint});
    }
    frames_line_ = line_;
    if (t->size() < 2 || !ParseCount((*t)[1], frames_) || frames_ > kMaxFrames) {
      Fail({.what = "bad frame count",
            .where = Where(line_, 1),
            .expected = fmt::format("a whole number of frames from 0 to {}", kMaxFrames),
            .got = t->size() < 2 ? std::string("Frames: alone") : Quote((*t)[1]),
            .hint = "Frames: gives the number of rows that follow Frame Time:"});
    }
    ExpectNoMore(*t, 2, "Frames: <count>");

    t = NextStatement();
    if (!t || t->size() < 2 || (*t)[0] != "Frame" || (*t)[1] != "Time:") {
      Fail({.what = "missing Frame Time line",
            .where = t ? Where(line_, 0) : Where(LastLine()),
            .expected = "a line Frame Time: <seconds> after Frames:",
            .got = t ? Quote(lines_[line_]) : std::string("end of file"),
            .hint = "the frame time is the sampling interval in seconds, e.g. Frame Time: "
                    "0.0083333 for 120 Hz"});
    }
    const std::string_view field = t->size() > 2 ? (*t)[2] : std::string_view();
    frame_time_ = ReadNumber(field, line_, 2, [] { return std::string("Frame Time"); });
    if (!(frame_time_ > 0.0)) {
      Fail({.what = "frame time not positive",
            .where = Where(line_, 2),
            .expected = "a sampling interval above 0 s",
            .got = Quote(field),
            .hint = "Frame Time: is the time between frames in seconds, e.g. 0.0083333 for "
                    "120 Hz"});
    }
    ExpectNoMore(*t, 3, "Frame Time: <seconds>");
    first_row_ = next_;
  }

  // --- roles and the rest pose ----------------------------------------------------

  std::string JointList() const {
    std::string got;
    std::size_t listed = 0;
    for (; listed < joints_.size(); ++listed) {
      const std::size_t extra = (listed ? 2 : 0) + joints_[listed].name.size();
      if (got.size() + extra > kMaxNameListChars) break;
      if (listed) got += ", ";
      got += joints_[listed].name;
    }
    if (listed < joints_.size()) got += fmt::format(", ... ({} joints)", joints_.size());
    return got;
  }

  std::string MapSource() const {
    return names_.source.empty() ? std::string("GaitReadOptions::bvh_joints")
                                 : fmt::format("the role map {}", names_.source);
  }

  void FindRoles() {
    for (int role = 0; role < kRoles; ++role) {
      const std::string& given = GivenName(names_, role);
      std::vector<int> found;
      for (int j = 0; j < static_cast<int>(joints_.size()); ++j) {
        const bool match =
            given.empty() ? IsCommonName(joints_[j].name, role) : joints_[j].name == given;
        if (match) found.push_back(j);
      }
      if (found.empty()) FailNoJoint(role, given);
      if (found.size() > 1) {
        Fail({.what = fmt::format("two joints for role {}", kRoleKeys[role]),
              .where = Where(joints_[found[1]].line, 1),
              .expected = fmt::format("one joint for the {} role", kRoleKeys[role]),
              .got = fmt::format("{} (line {}) and {} (line {})", Quote(joints_[found[0]].name),
                                 joints_[found[0]].line + 1, Quote(joints_[found[1]].name),
                                 joints_[found[1]].line + 1),
              .hint = fmt::format("name the one meant for {} in a role map (--bvh-map, "
                                  "docs/gait-files.md)",
                                  kRoleKeys[role])});
      }
      role_[role] = found[0];
    }
  }

  [[noreturn]] void FailNoJoint(int role, const std::string& given) const {
    std::string hint;
    if (given.empty()) {
      hint = fmt::format(
          "the names tried (any case, after a prefix such as mixamorig:) are {}; "
          "name the joint in a role map (--bvh-map, docs/gait-files.md)",
          CommonNamesList(role));
    } else {
      hint = fmt::format("{} names {}: correct it to one of the file's joints", MapSource(),
                         Quote(given));
      for (const Joint& j : joints_) {
        if (EqualsIgnoringCase(j.name, given)) {
          hint = fmt::format("the file has {}; joint names in a role map are case-sensitive",
                             Quote(j.name));
          break;
        }
      }
    }
    Fail({.what = fmt::format("no joint for role {}", kRoleKeys[role]),
          .where = path_,
          .expected = given.empty() ? fmt::format("a joint named like {} ({})",
                                                  kCommonNames[role][0], kRoleKeys[role])
                                    : fmt::format("a joint named {}", Quote(given)),
          .got = JointList(),
          .hint = hint});
  }

  bool IsBelow(int lower, int upper) const {
    for (int j = joints_[lower].parent; j >= 0; j = joints_[j].parent)
      if (j == upper) return true;
    return false;
  }

  void CheckChains() {
    constexpr std::array<std::pair<int, int>, 6> kChains = {{{kLeftThigh, kPelvis},
                                                             {kLeftShank, kLeftThigh},
                                                             {kLeftFoot, kLeftShank},
                                                             {kRightThigh, kPelvis},
                                                             {kRightShank, kRightThigh},
                                                             {kRightFoot, kRightShank}}};
    for (const auto& [lower, upper] : kChains) {
      if (IsBelow(role_[lower], role_[upper])) continue;
      Fail({.what = fmt::format("the {} joint is not below the {} joint", kRoleKeys[lower],
                                kRoleKeys[upper]),
            .where = Where(joints_[role_[lower]].line, 1),
            .expected = fmt::format("{} ({}) inside the block of {} ({})",
                                    Quote(joints_[role_[lower]].name), kRoleKeys[lower],
                                    Quote(joints_[role_[upper]].name), kRoleKeys[upper]),
            .got = joints_[role_[lower]].parent < 0
                       ? std::string("the root")
                       : fmt::format("its parent {}",
                                     Quote(joints_[joints_[role_[lower]].parent].name)),
            .hint = "each leg is a chain pelvis > thigh > shank > foot; map the roles to such "
                    "joints (--bvh-map, docs/gait-files.md)"});
    }
    const int left = role_[kLeftThigh], right = role_[kRightThigh];
    if (left == right || IsBelow(left, right) || IsBelow(right, left)) {
      Fail({.what = "the left and right legs share a joint",
            .where = Where(joints_[std::max(left, right)].line, 1),
            .expected = "left_thigh and right_thigh on two separate branches below the pelvis",
            .got = fmt::format("left_thigh {}, right_thigh {}", Quote(joints_[left].name),
                               Quote(joints_[right].name)),
            .hint = "map each thigh role to its own leg's joint (--bvh-map, docs/gait-files.md)"});
    }
  }

  // From `upper` to `lower` (below it) at rest: the offsets on the way, summed.
  Vector3d RestVector(int upper, int lower) const {
    Vector3d v = Vector3d::Zero();
    for (int j = lower; j != upper; j = joints_[j].parent) v += joints_[j].offset;
    return v;
  }

  // The same in one frame: each offset turned by its parent's global rotation.
  Vector3d FrameVector(int upper, int lower) const {
    Vector3d v = Vector3d::Zero();
    for (int j = lower; j != upper; j = joints_[j].parent)
      v += global_[joints_[j].parent] * joints_[j].offset;
    return v;
  }

  // The pelvis's up and left axes at rest (BVH's rest pose, every rotation zero, is
  // upright), from the geometry rather than assumed: up is the axis the legs point
  // down along, left the join of the thighs' joints.
  void FindRestFrame() {
    Vector3d legs = Vector3d::Zero();
    for (const auto& [upper, lower] :
         {std::pair{kLeftThigh, kLeftShank}, std::pair{kLeftShank, kLeftFoot},
          std::pair{kRightThigh, kRightShank}, std::pair{kRightShank, kRightFoot}}) {
      const Vector3d segment = RestVector(role_[upper], role_[lower]);
      if (!(segment.squaredNorm() > 0.0)) {
        const bool thigh = upper == kLeftThigh || upper == kRightThigh;
        Fail({.what = fmt::format("zero-length {} segment", thigh ? "thigh" : "shank"),
              .where = Where(joints_[role_[lower]].line, 1),
              .expected = fmt::format("{} ({}) away from {} ({}) at rest",
                                      Quote(joints_[role_[lower]].name), kRoleKeys[lower],
                                      Quote(joints_[role_[upper]].name), kRoleKeys[upper]),
              .got = fmt::format("offsets summing to ({:g}, {:g}, {:g})", segment.x(), segment.y(),
                                 segment.z()),
              .hint = "the segment's direction is the offset between the joints: map the role to "
                      "the joint at the segment's end (--bvh-map)"});
      }
      legs += segment;
    }
    int axis = 0;
    legs.cwiseAbs().maxCoeff(&axis);
    if (!(std::abs(legs[axis]) > 0.0 && std::abs(legs[axis]) >= kUprightShare * legs.norm())) {
      Fail({.what = "no vertical axis in the rest pose",
            .where = path_,
            .expected = "the legs at rest pointing down along one of the axes (within 45 deg)",
            .got = fmt::format("thighs and shanks summing to ({:g}, {:g}, {:g})", legs.x(),
                               legs.y(), legs.z()),
            .hint = "the BVH rest pose (every rotation zero) must stand upright; check the "
                    "OFFSETs of the roles' joints"});
    }
    up_rest_ = Vector3d::Zero();
    up_rest_[axis] = legs[axis] > 0.0 ? -1.0 : 1.0;

    const Vector3d across = RestVector(role_[kPelvis], role_[kLeftThigh]) -
                            RestVector(role_[kPelvis], role_[kRightThigh]);
    const Vector3d lateral = across - across.dot(up_rest_) * up_rest_;
    if (!(lateral.norm() > kMinLateralShare * across.norm())) {
      Fail({.what = "the thighs are not side by side",
            .where = Where(joints_[role_[kLeftThigh]].line, 1),
            .expected = "the left thigh's joint beside the right one at rest, across the up axis",
            .got = fmt::format("right to left ({:g}, {:g}, {:g}), up {}", across.x(), across.y(),
                               across.z(), "XYZ"[axis]),
            .hint = "the pelvis's left axis comes from the thighs' positions: check their OFFSETs "
                    "and the thigh roles (--bvh-map)"});
    }
    left_rest_ = lateral.normalized();

    // Only the joints from the root down to the roles' need rotations in each frame.
    needed_.assign(joints_.size(), false);
    for (const int r : role_)
      for (int j = r; j >= 0 && !needed_[j]; j = joints_[j].parent) needed_[j] = true;
  }

  // --- frames ---------------------------------------------------------------------

  std::string ChannelLabel(std::size_t c) const {
    for (const Joint& j : joints_) {
      if (c >= j.first_channel && c < j.first_channel + j.channels.size())
        return fmt::format("channel {} ({} of {})", c + 1,
                           ChannelName(j.channels[c - j.first_channel]), j.name);
    }
    return fmt::format("channel {}", c + 1);
  }

  void CheckRowWidth(const Tokens& fields, std::size_t line) const {
    const std::size_t count = fields.size();
    if (count == channel_count_) return;
    const bool fewer = count < channel_count_;
    Fail({.what = "wrong number of channel values",
          .where = Where(line, fewer ? count : channel_count_),
          .expected = fmt::format("{} values, one per channel of the hierarchy", channel_count_),
          .got = count == 0 ? std::string("a blank line")
                 : fewer    ? fmt::format("{} values, the last {}", count, Quote(fields[count - 1]))
                            : fmt::format("{} values, the first extra {}", count,
                                          Quote(fields[channel_count_])),
          .hint = fewer ? fmt::format("{} onward is missing; the file may have been cut off",
                                      ChannelLabel(count))
                        : "the hierarchy declares fewer channels than the row holds, or rows "
                          "were joined"});
  }

  // The joints' global rotations for one row: parent's global * local, the local one
  // composed from the rotation channels in the order they are listed.
  void Pose(const std::vector<double>& values) {
    for (std::size_t j = 0; j < joints_.size(); ++j) {
      if (!needed_[j]) continue;
      const Joint& joint = joints_[j];
      Matrix3d local = Matrix3d::Identity();
      for (std::size_t k = 0; k < joint.channels.size(); ++k) {
        const Channel& c = joint.channels[k];
        if (!c.rotation) continue;  // translations turn no segment
        const double angle = values[joint.first_channel + k] * kDegToRad;
        local = local * Eigen::AngleAxisd(angle, Vector3d::Unit(c.axis)).toRotationMatrix();
      }
      global_[j] = joint.parent < 0 ? local : Matrix3d(global_[joint.parent] * local);
    }
  }

  std::string FramesSaid() const {
    return fmt::format("{} row{}, as Frames: on line {} says", frames_, frames_ == 1 ? "" : "s",
                       frames_line_ + 1);
  }

  GaitRecording ReadFrames() {
    std::size_t end = lines_.size();
    while (end > first_row_ && IsBlank(lines_[end - 1])) --end;
    const std::size_t rows = end - first_row_;
    GaitRecording rec;
    const std::size_t expected = std::min<std::size_t>(rows, static_cast<std::size_t>(frames_));
    for (auto* v : {&rec.time, &rec.hip_flexion_left, &rec.hip_flexion_right, &rec.knee_angle_left,
                    &rec.knee_angle_right})
      v->reserve(expected);
    global_.assign(joints_.size(), Matrix3d::Identity());
    std::vector<double> values(channel_count_);
    for (std::size_t r = 0; r < rows; ++r) {
      const std::size_t line = first_row_ + r;
      if (r == static_cast<std::size_t>(frames_)) {
        Fail({.what = "more frames than Frames: says",
              .where = Where(line),
              .expected = FramesSaid(),
              .got = fmt::format("{} rows after Frame Time:", rows),
              .hint = "Frames: must count the rows; it is wrong, or rows were appended"});
      }
      const Tokens fields = SplitWhitespace(lines_[line]);
      CheckRowWidth(fields, line);
      for (std::size_t c = 0; c < channel_count_; ++c)
        values[c] = ReadNumber(fields[c], line, c, [&] { return ChannelLabel(c); });
      Pose(values);
      AddFrame(rec, r);
    }
    if (rows < static_cast<std::size_t>(frames_)) {
      Fail({.what = "fewer frames than Frames: says",
            .where = Where(end == 0 ? 0 : end - 1),
            .expected = FramesSaid(),
            .got = fmt::format("{} row{} after Frame Time:", rows, rows == 1 ? "" : "s"),
            .hint = "the file may have been cut off, or Frames: is wrong"});
    }
    return rec;
  }

  void AddFrame(GaitRecording& rec, std::size_t r) const {
    const Matrix3d& pelvis = global_[role_[kPelvis]];
    const Vector3d up = pelvis * up_rest_;
    const Vector3d left = pelvis * left_rest_;
    const Vector3d forward = left.cross(up);
    rec.time.push_back(static_cast<double>(r) * frame_time_);
    for (const int side : {0, 1}) {
      const int thigh = role_[side == 0 ? kLeftThigh : kRightThigh];
      const int shank = role_[side == 0 ? kLeftShank : kRightShank];
      const int foot = role_[side == 0 ? kLeftFoot : kRightFoot];
      const double hip = SagittalAngle(FrameVector(thigh, shank), up, forward);
      const double shank_angle = SagittalAngle(FrameVector(shank, foot), up, forward);
      // Flexion turns the shank backwards from the thigh; Gait2392's knee_angle is its negative.
      const double knee_flexion = Wrap(hip - shank_angle);
      (side == 0 ? rec.hip_flexion_left : rec.hip_flexion_right).push_back(Wrap(hip));
      (side == 0 ? rec.knee_angle_left : rec.knee_angle_right).push_back(Wrap(-knee_flexion));
    }
  }

  std::string_view text_;
  const std::string& path_;
  const BvhJointNames& names_;
  std::vector<std::string_view> lines_;  // views into text_
  std::size_t next_ = 0;                 // the next line NextStatement looks at
  std::size_t line_ = 0;                 // the line of the statement just read
  std::vector<Joint> joints_;            // in file order: a parent before its children
  std::size_t channel_count_ = 0;
  std::int64_t frames_ = 0;
  std::size_t frames_line_ = 0;
  double frame_time_ = 0.0;
  std::size_t first_row_ = 0;
  std::array<int, kRoles> role_{};  // joint index of each Role
  Vector3d up_rest_, left_rest_;    // the pelvis's axes at rest
  std::vector<bool> needed_;        // joints whose rotation a frame needs
  std::vector<Matrix3d> global_;    // this frame's global rotations
};

}  // namespace

GaitRecording ParseBvhAngles(std::string_view text, const std::string& path,
                             const BvhJointNames& joints) {
  return BvhParser(text, path, joints).Parse();
}

}  // namespace bipedgen::runtime
