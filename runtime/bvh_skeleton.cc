#include <bipedgen/runtime/bvh_skeleton.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <system_error>
#include <utility>

#include <bipedgen/model/input_error.h>
#include <bipedgen/runtime/gait_text.h>

namespace bipedgen::runtime {
namespace {

using gait_text::EqualsIgnoringCase;
using gait_text::IsBlank;
using gait_text::NumberStatus;
using gait_text::ParseNumber;
using gait_text::Quote;
using gait_text::SplitLines;
using gait_text::SplitWhitespace;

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

constexpr std::array<std::string_view, 6> kChannelNames = {"Xposition", "Yposition", "Zposition",
                                                           "Xrotation", "Yrotation", "Zrotation"};

[[noreturn]] void Fail(InputError::Parts parts) { throw InputError(std::move(parts)); }

// A whole token of decimal digits: a count (of channels or frames).
bool ParseCount(std::string_view s, std::int64_t& value) {
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  return ec == std::errc() && ptr == s.data() + s.size() && value >= 0;
}

// `place()` names the number in messages; it is called only for one that is bad,
// so that the rows' thousands of good numbers cost no formatting.
template <class Place>
double ReadNumber(std::string_view field, const std::string& path, std::size_t line, std::size_t column,
                  const Place& place) {
  double value = 0.0;
  switch (ParseNumber(field, value)) {
    case NumberStatus::kOk:
      return value;
    case NumberStatus::kNotNumber:
      Fail({.what = fmt::format("non-numeric value in {}", place()),
            .where = BvhWhere(path, line, column),
            .expected = "a decimal number such as -12.5 or 1.25e-3",
            .got = Quote(field),
            .hint = field.find(',') != std::string_view::npos
                        ? "write a decimal point, not a comma"
                        : "the whole field must be one decimal number, without units or text"});
    case NumberStatus::kNotFinite:
      Fail({.what = fmt::format("not a finite number in {}", place()),
            .where = BvhWhere(path, line, column),
            .expected = "a finite decimal number",
            .got = Quote(field),
            .hint = "gaps (marker dropouts) must be filled, e.g. interpolated, before reading; "
                    "no frame is skipped"});
    case NumberStatus::kOutOfRange:
      Fail({.what = fmt::format("number out of range in {}", place()),
            .where = BvhWhere(path, line, column),
            .expected = "a number a double can hold",
            .got = Quote(field),
            .hint = "the value is corrupt"});
  }
  return value;  // unreachable: every status is handled above
}

// The HIERARCHY and the MOTION header, statement by statement.
class HierarchyReader {
 public:
  HierarchyReader(std::string_view text, const std::string& path) : text_(text), path_(path) {}

  BvhSkeleton Read() {
    s_.lines = SplitLines(text_);
    ReadHierarchy();
    ReadMotionHeader();
    return std::move(s_);
  }

 private:
  std::string Where(std::size_t line) const { return BvhWhere(path_, line); }
  std::string Where(std::size_t line, std::size_t column) const { return BvhWhere(path_, line, column); }

  // --- statements: one a line, its first token the keyword -----------------------

  // The next non-blank line's tokens, or nullopt at the end of the file.
  std::optional<Tokens> NextStatement() {
    while (next_ < s_.lines.size() && IsBlank(s_.lines[next_])) ++next_;
    if (next_ == s_.lines.size()) return std::nullopt;
    line_ = next_++;
    return SplitWhitespace(s_.lines[line_]);
  }

  // Where the text ends, for errors about what is missing there.
  std::size_t LastLine() const { return s_.lines.empty() ? 0 : s_.lines.size() - 1; }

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
    if (depth > kMaxDepth || s_.joints.size() == kMaxJoints) {
      Fail({.what = depth > kMaxDepth ? "hierarchy too deep" : "too many joints",
            .where = Where(line_, 0),
            .expected = depth > kMaxDepth ? fmt::format("joints nested at most {} deep", kMaxDepth)
                                          : fmt::format("at most {} joints", kMaxJoints),
            .got = depth > kMaxDepth
                       ? fmt::format("joint {} at depth {}", Quote(name), depth)
                       : fmt::format("{} joints at joint {}", s_.joints.size() + 1, Quote(name)),
            .hint = "no motion-capture skeleton comes near this: the file is corrupt, or "
                    "closing braces are missing"});
    }
    const int index = static_cast<int>(s_.joints.size());
    BvhJoint joint;
    joint.name = name;
    joint.parent = parent;
    joint.line = line_;
    s_.joints.push_back(std::move(joint));
    if (!open) ExpectOpeningBrace(fmt::format("joint {}", name));

    bool has_offset = false, has_channels = false;
    while (true) {
      auto t = NextStatement();
      if (!t || (*t)[0] == "MOTION" || (*t)[0] == "ROOT")
        FailUnclosed(t, fmt::format("joint {}", name), s_.joints[index].line);
      const std::string_view key = (*t)[0];
      if (key == "OFFSET") {
        if (has_offset) FailTwice("OFFSET", name);
        s_.joints[index].offset = ReadOffset(*t, name);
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
        if (!has_offset) FailNoOffset(name, s_.joints[index].line);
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
      offset[k] = ReadNumber(t[k + 1], path_, line_, k + 1,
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
    const std::string& name = s_.joints[joint].name;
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
    BvhJoint& j = s_.joints[joint];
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
      const BvhChannel c{.rotation = index >= 3, .axis = index % 3};
      for (const BvhChannel& before : j.channels) {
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
    j.first_channel = s_.channel_count;
    s_.channel_count += j.channels.size();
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
    s_.frames_line = line_;
    if (t->size() < 2 || !ParseCount((*t)[1], s_.frames) || s_.frames > kMaxFrames) {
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
            .got = t ? Quote(s_.lines[line_]) : std::string("end of file"),
            .hint = "the frame time is the sampling interval in seconds, e.g. Frame Time: "
                    "0.0083333 for 120 Hz"});
    }
    const std::string_view field = t->size() > 2 ? (*t)[2] : std::string_view();
    s_.frame_time = ReadNumber(field, path_, line_, 2, [] { return std::string("Frame Time"); });
    if (!(s_.frame_time > 0.0)) {
      Fail({.what = "frame time not positive",
            .where = Where(line_, 2),
            .expected = "a sampling interval above 0 s",
            .got = Quote(field),
            .hint = "Frame Time: is the time between frames in seconds, e.g. 0.0083333 for "
                    "120 Hz"});
    }
    ExpectNoMore(*t, 3, "Frame Time: <seconds>");
    s_.first_row = next_;
  }

  std::string_view text_;
  const std::string& path_;
  BvhSkeleton s_;
  std::size_t next_ = 0;  // the next line NextStatement looks at
  std::size_t line_ = 0;  // the line of the statement just read
};

std::string ChannelLabel(const BvhSkeleton& s, std::size_t c) {
  for (const BvhJoint& j : s.joints) {
    if (c >= j.first_channel && c < j.first_channel + j.channels.size())
      return fmt::format("channel {} ({} of {})", c + 1,
                         BvhChannelName(j.channels[c - j.first_channel]), j.name);
  }
  return fmt::format("channel {}", c + 1);
}

void CheckRowWidth(const BvhSkeleton& s, const std::string& path, const Tokens& fields, std::size_t line) {
  const std::size_t count = fields.size();
  if (count == s.channel_count) return;
  const bool fewer = count < s.channel_count;
  Fail({.what = "wrong number of channel values",
        .where = BvhWhere(path, line, fewer ? count : s.channel_count),
        .expected = fmt::format("{} values, one per channel of the hierarchy", s.channel_count),
        .got = count == 0 ? std::string("a blank line")
               : fewer    ? fmt::format("{} values, the last {}", count, Quote(fields[count - 1]))
                          : fmt::format("{} values, the first extra {}", count,
                                        Quote(fields[s.channel_count])),
        .hint = fewer ? fmt::format("{} onward is missing; the file may have been cut off",
                                    ChannelLabel(s, count))
                      : "the hierarchy declares fewer channels than the row holds, or rows "
                        "were joined"});
}

std::string FramesSaid(const BvhSkeleton& s) {
  return fmt::format("{} row{}, as Frames: on line {} says", s.frames, s.frames == 1 ? "" : "s",
                     s.frames_line + 1);
}

}  // namespace

void ReadBvhFrames(const BvhSkeleton& s, const std::string& path,
                   const std::function<void(std::size_t frame, const std::vector<double>& values)>& frame) {
  std::size_t end = s.lines.size();
  while (end > s.first_row && IsBlank(s.lines[end - 1])) --end;
  const std::size_t rows = end - s.first_row;
  std::vector<double> values(s.channel_count);
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t line = s.first_row + r;
    if (r == static_cast<std::size_t>(s.frames)) {
      Fail({.what = "more frames than Frames: says",
            .where = BvhWhere(path, line),
            .expected = FramesSaid(s),
            .got = fmt::format("{} rows after Frame Time:", rows),
            .hint = "Frames: must count the rows; it is wrong, or rows were appended"});
    }
    const Tokens fields = SplitWhitespace(s.lines[line]);
    CheckRowWidth(s, path, fields, line);
    for (std::size_t c = 0; c < s.channel_count; ++c)
      values[c] = ReadNumber(fields[c], path, line, c, [&] { return ChannelLabel(s, c); });
    frame(r, values);
  }
  if (rows < static_cast<std::size_t>(s.frames)) {
    Fail({.what = "fewer frames than Frames: says",
          .where = BvhWhere(path, end == 0 ? 0 : end - 1),
          .expected = FramesSaid(s),
          .got = fmt::format("{} row{} after Frame Time:", rows, rows == 1 ? "" : "s"),
          .hint = "the file may have been cut off, or Frames: is wrong"});
  }
}

std::string_view BvhChannelName(const BvhChannel& c) { return kChannelNames[(c.rotation ? 3 : 0) + c.axis]; }

std::string BvhWhere(const std::string& path, std::size_t line) { return fmt::format("{}:{}", path, line + 1); }
std::string BvhWhere(const std::string& path, std::size_t line, std::size_t column) {
  return fmt::format("{}:{}:{}", path, line + 1, column + 1);
}

BvhSkeleton ReadBvhSkeleton(std::string_view text, const std::string& path) {
  return HierarchyReader(text, path).Read();
}

}  // namespace bipedgen::runtime
