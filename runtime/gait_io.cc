#include <bipedgen/runtime/gait_io.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <numbers>
#include <optional>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <bipedgen/model/input_error.h>
#include <bipedgen/runtime/bvh_reader.h>
#include <bipedgen/runtime/gait_text.h>
#include <bipedgen/model/input_file.h>
#include <bipedgen/model/input_text.h>

namespace bipedgen::runtime {
namespace {

using gait_text::EqualsIgnoringCase;
using gait_text::IsBlank;
using gait_text::NumberStatus;
using gait_text::ParseNumber;
using gait_text::Quote;
using gait_text::SplitLines;
using gait_text::SplitWhitespace;
using gait_text::ToLower;
using gait_text::Trim;

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kMaxAngleDeg = 180.0;
constexpr double kMaxAngleRad = std::numbers::pi;
// A recording of human walking is a few hundred KB (400 bytes a sample at
// 100-200 Hz); a file beyond this is not one, and would only fill the memory.
constexpr std::size_t kMaxGaitFileBytes = std::size_t{256} << 20;
constexpr std::size_t kMaxColumnListChars = 80;
// A rate needs two samples, whatever the options ask for.
constexpr int kMinSamplesForRate = 2;

enum class Format { kOpenSim, kCsv, kBvh };

[[noreturn]] void Fail(InputError::Parts parts) { throw InputError(std::move(parts)); }

// Every comma separates, so an empty field stays a field (and is reported).
std::vector<std::string_view> SplitCommas(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      fields.push_back(Trim(line.substr(start)));
      return fields;
    }
    fields.push_back(Trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

std::string FormatName(Format f) {
  switch (f) {
    case Format::kOpenSim:
      return "opensim";
    case Format::kCsv:
      return "csv";
    case Format::kBvh:
      return "bvh";
  }
  return "";  // unreachable: every format is named above
}

// The four angle columns, with the option that names each (for hints).
struct AngleColumn {
  const std::string* name;
  const char* option;
  std::vector<double> GaitRecording::*out;
};

std::array<AngleColumn, 4> AngleColumns(const GaitColumns& c) {
  return {{
      {&c.hip_flexion_left, "hip_flexion_left", &GaitRecording::hip_flexion_left},
      {&c.hip_flexion_right, "hip_flexion_right", &GaitRecording::hip_flexion_right},
      {&c.knee_angle_left, "knee_angle_left", &GaitRecording::knee_angle_left},
      {&c.knee_angle_right, "knee_angle_right", &GaitRecording::knee_angle_right},
  }};
}

// The column-name line and where the rows begin, however the format got there.
struct Header {
  AngleUnit unit = AngleUnit::kDegrees;
  std::string unit_source;      // for hints: who said what the unit is
  std::size_t names_index = 0;  // 0-based index into the lines
  std::vector<std::string_view> names;
};

// The file's whole text; errors for a path that is not a readable file.
std::string LoadText(const std::string& path) {
  FileText f = ReadRegularFile(path, kMaxGaitFileBytes);
  switch (f.problem) {
    case FileProblem::kNone:
      break;
    case FileProblem::kMissing:
      Fail({.what = "file not found",
            .where = path,
            .expected = "an existing gait recording",
            .got = "no such file",
            .hint = "check the path; relative paths start from the working directory"});
    case FileProblem::kDirectory:
    case FileProblem::kSpecial:
      Fail({.what = "not a regular file",
            .where = path,
            .expected = "a gait recording file",
            .got = DescribeFileProblem(f),
            .hint = "give the path of the .mot, .sto, .csv or .bvh file itself"});
    case FileProblem::kTooLarge:
      Fail({.what = "gait file too large",
            .where = path,
            .expected = fmt::format("a recording of at most {}", DescribeSize(kMaxGaitFileBytes)),
            .got = DescribeFileProblem(f),
            .hint = "a recording of human walking is a few hundred KB; cut the file to the walk"});
    case FileProblem::kUnreadable:
      Fail({.what = "cannot read file",
            .where = path,
            .expected = "a readable file",
            .got = "open or read failed: " + f.detail,
            .hint = "check the file's permissions"});
  }
  return std::move(f.text);
}

// Spreadsheet programs start CSV files with a UTF-8 byte-order mark.
std::string_view WithoutBom(std::string_view text) {
  constexpr std::string_view kBom = "\xEF\xBB\xBF";
  if (text.starts_with(kBom)) text.remove_prefix(kBom.size());
  return text;
}

void CheckNotEmpty(std::string_view text, const std::string& path, Format format) {
  if (text.find_first_not_of(" \t\r\n\f\v") != std::string_view::npos) return;
  const char* expected = "a header line and rows";
  if (format == Format::kOpenSim) expected = "an OpenSim header, column names and rows";
  if (format == Format::kBvh) expected = "a BVH HIERARCHY and MOTION section";
  Fail({.what = "empty file",
        .where = path,
        .expected = expected,
        .got = text.empty() ? "0 bytes" : fmt::format("{} blank lines", SplitLines(text).size()),
        .hint = "the recording was not written, or was written elsewhere"});
}

// The OpenSim and CSV readers: a header naming the columns, then a row a sample.
class Reader {
 public:
  Reader(std::string_view text, std::string path, Format format, const GaitReadOptions& options)
      : path_(std::move(path)), format_(format), options_(options), text_(text) {}

  // The times and angles, before the length checks every format shares.
  GaitRecording Parse() {
    lines_ = SplitLines(text_);
    Header header = format_ == Format::kOpenSim ? ReadOpenSimHeader() : ReadCsvHeader();
    FindColumns(header);
    return ReadRows(header);
  }

 private:
  std::string Where(std::size_t index) const { return fmt::format("{}:{}", path_, index + 1); }
  std::string Where(std::size_t index, std::size_t column) const {
    return fmt::format("{}:{}:{}", path_, index + 1, column + 1);
  }
  // "column 8 (hip_flexion_r)", 1-based like the location.
  std::string ColumnLabel(const Header& h, std::size_t column) const {
    return fmt::format("column {} ({})", column + 1, h.names[column]);
  }

  std::vector<std::string_view> Split(std::string_view line) const {
    return format_ == Format::kOpenSim ? SplitWhitespace(line) : SplitCommas(line);
  }

  std::size_t FirstNonBlank(std::size_t from) const {
    while (from < lines_.size() && IsBlank(lines_[from])) ++from;
    return from;
  }

  Header ReadOpenSimHeader() const {
    std::optional<std::size_t> end_index;
    for (std::size_t i = 0; i < lines_.size(); ++i) {
      if (Trim(lines_[i]) == "endheader") {
        end_index = i;
        break;
      }
    }
    if (!end_index) FailMissingEndheader();

    Header h;
    std::optional<std::size_t> unit_line;
    for (std::size_t i = 0; i < *end_index; ++i) {
      const auto line = Trim(lines_[i]);
      const auto eq = line.find('=');
      if (eq == std::string_view::npos || Trim(line.substr(0, eq)) != "inDegrees") continue;
      const auto value = Trim(line.substr(eq + 1));
      if (value == "yes") {
        h.unit = AngleUnit::kDegrees;
      } else if (value == "no") {
        h.unit = AngleUnit::kRadians;
      } else {
        Fail({.what = "unknown inDegrees value",
              .where = Where(i),
              .expected = "inDegrees=yes or inDegrees=no",
              .got = Quote(value),
              .hint = "OpenSim writes yes (degrees) or no (radians), in lower case"});
      }
      unit_line = i;
    }
    if (!unit_line) {
      // Guessing would scale every angle by 57 without a trace; refuse instead.
      Fail({.what = "the header does not give the angle unit",
            .where = Where(*end_index),
            .expected = "a line inDegrees=yes or inDegrees=no before endheader",
            .got = fmt::format("no inDegrees line in the {} header lines", *end_index),
            .hint = "add inDegrees=yes if the angles are in degrees (OpenSim IK output), "
                    "inDegrees=no if in radians"});
    }
    h.unit_source = fmt::format("inDegrees={} on line {}",
                                h.unit == AngleUnit::kDegrees ? "yes" : "no", *unit_line + 1);

    h.names_index = FirstNonBlank(*end_index + 1);
    if (h.names_index == lines_.size()) {
      Fail({.what = "no column names after endheader",
            .where = Where(*end_index),
            .expected = "a line of column names starting with time",
            .got = "end of file",
            .hint = "the file stops after its header; it may have been cut off"});
    }
    h.names = SplitWhitespace(lines_[h.names_index]);
    return h;
  }

  [[noreturn]] void FailMissingEndheader() const {
    std::string hint =
        "an OpenSim .mot/.sto header ends with a line 'endheader'; a CSV file needs the .csv "
        "extension";
    for (std::size_t i = 0; i < lines_.size(); ++i) {
      const auto line = Trim(lines_[i]);
      if (EqualsIgnoringCase(line, "endheader")) {
        hint = fmt::format("line {} says {}: the marker is case-sensitive, write endheader", i + 1,
                           Quote(line));
        break;
      }
      const auto fields = SplitWhitespace(line);
      if (!fields.empty() && fields[0] == "time") {
        hint = fmt::format("line {} looks like the column names: put a line endheader before it",
                           i + 1);
        break;
      }
    }
    Fail({.what = "missing endheader",
          .where = Where(lines_.size() - 1),
          .expected = "a line endheader closing the OpenSim header",
          .got = fmt::format("end of file after {} lines", lines_.size()),
          .hint = hint});
  }

  Header ReadCsvHeader() const {
    Header h;
    h.unit = options_.csv_angle_unit;
    h.unit_source = fmt::format("GaitReadOptions::csv_angle_unit = {}",
                                h.unit == AngleUnit::kDegrees ? "kDegrees" : "kRadians");
    h.names_index = FirstNonBlank(0);
    h.names = SplitCommas(lines_[h.names_index]);
    return h;
  }

  // Which field holds each angle (time is always field 0); fills angle_field_, angle_order_.
  void FindColumns(const Header& h) {
    const std::size_t line = h.names_index;
    if (h.names.empty() || h.names[0] != "time") {
      const std::string_view first = h.names.empty() ? std::string_view() : h.names[0];
      std::string hint = "the first column holds the sample times in seconds and is named time";
      if (EqualsIgnoringCase(first, "time")) hint += "; names are case-sensitive";
      if (first.starts_with('"')) hint += "; quoted names are not supported, remove the quotes";
      double number = 0.0;
      if (ParseNumber(first, number) == NumberStatus::kOk)
        hint = fmt::format("line {} holds numbers: the column-name line is missing", line + 1);
      if (format_ == Format::kCsv && h.names.size() == 1 &&
          first.find('\t') != std::string_view::npos)
        hint += "; this line has tabs but no commas: is it a .mot/.sto file?";
      Fail({.what = "first column is not time",
            .where = Where(line, 0),
            .expected = "a column named time",
            .got = Quote(first),
            .hint = hint});
    }
    const auto angles = AngleColumns(options_.columns);
    for (std::size_t a = 0; a < angles.size(); ++a) {
      const std::string& name = *angles[a].name;
      std::optional<std::size_t> found;
      for (std::size_t c = 1; c < h.names.size(); ++c) {
        if (h.names[c] != name) continue;
        if (found) {
          Fail({.what = fmt::format("column {} appears twice", name),
                .where = Where(line, c),
                .expected = "each column name once",
                .got = fmt::format("columns {} and {}", *found + 1, c + 1),
                .hint = "remove or rename one of them so the reader knows which to use"});
        }
        found = c;
      }
      if (!found) FailMissingColumn(h, name, angles[a].option);
      angle_field_[a] = *found;
    }
    // Check a row left to right, so the first bad field is the one reported.
    for (std::size_t a = 0; a < angle_order_.size(); ++a) angle_order_[a] = a;
    std::sort(angle_order_.begin(), angle_order_.end(),
              [&](std::size_t x, std::size_t y) { return angle_field_[x] < angle_field_[y]; });
  }

  [[noreturn]] void FailMissingColumn(const Header& h, const std::string& name,
                                      const char* option) const {
    std::string got;
    std::size_t listed = 0;
    for (; listed < h.names.size(); ++listed) {
      const std::size_t extra = (listed ? 2 : 0) + h.names[listed].size();
      if (got.size() + extra > kMaxColumnListChars) break;
      if (listed) got += ", ";
      got += EscapeForMessage(h.names[listed]);
    }
    if (listed < h.names.size()) got += fmt::format(", ... ({} columns)", h.names.size());
    std::string hint =
        fmt::format("set GaitReadOptions::columns.{} to the file's name for it", option);
    for (const auto n : h.names) {
      if (EqualsIgnoringCase(n, name)) {
        hint = fmt::format("the file has {}; names are case-sensitive, or {}", Quote(n), hint);
        break;
      }
    }
    Fail({.what = fmt::format("missing column {}", name),
          .where = Where(h.names_index),
          .expected = fmt::format("a column named {}", name),
          .got = got,
          .hint = hint});
  }

  double ParseField(const Header& h, std::string_view field, std::size_t index,
                    std::size_t column) const {
    double value = 0.0;
    switch (ParseNumber(field, value)) {
      case NumberStatus::kOk:
        return value;
      case NumberStatus::kNotNumber: {
        std::string hint = "the whole field must be one decimal number, without units or text";
        if (field.empty()) hint = "a value is missing; fill the gap before reading";
        if (field.find(',') != std::string_view::npos) hint = "write a decimal point, not a comma";
        Fail({.what = fmt::format("non-numeric field in {}", ColumnLabel(h, column)),
              .where = Where(index, column),
              .expected = "a decimal number such as -12.5 or 1.25e-3",
              .got = Quote(field),
              .hint = hint});
      }
      case NumberStatus::kNotFinite:
        Fail({.what = fmt::format("not a finite number in {}", ColumnLabel(h, column)),
              .where = Where(index, column),
              .expected = "a finite decimal number",
              .got = Quote(field),
              .hint = "gaps (marker dropouts) must be filled, e.g. interpolated, before reading; "
                      "no sample is skipped"});
      case NumberStatus::kOutOfRange:
        Fail({.what = fmt::format("number out of range in {}", ColumnLabel(h, column)),
              .where = Where(index, column),
              .expected = "a number a double can hold",
              .got = Quote(field),
              .hint = "the value is corrupt or in the wrong unit"});
    }
    return value;  // unreachable: every status is handled above
  }

  void CheckAngle(const Header& h, std::string_view field, double value, std::size_t index,
                  std::size_t column) const {
    const bool degrees = h.unit == AngleUnit::kDegrees;
    if (std::abs(value) <= (degrees ? kMaxAngleDeg : kMaxAngleRad)) return;
    std::string hint;
    if (degrees) {
      hint = fmt::format(
          "angles are read as degrees ({}); one beyond +-180 is wrapped or corrupt: "
          "unwrap or repair it",
          h.unit_source);
    } else {
      hint =
          fmt::format("angles are read as radians ({}); if they are in degrees, {}", h.unit_source,
                      format_ == Format::kOpenSim ? "the header must say inDegrees=yes"
                                                  : "set csv_angle_unit = AngleUnit::kDegrees");
    }
    Fail({.what = fmt::format("angle out of range in {}", ColumnLabel(h, column)),
          .where = Where(index, column),
          .expected = degrees ? "an angle within +-180 degrees" : "an angle within +-pi radians",
          .got = Quote(field),
          .hint = hint});
  }

  GaitRecording ReadRows(const Header& h) const {
    const std::size_t width = h.names.size();
    const double to_rad = h.unit == AngleUnit::kDegrees ? kDegToRad : 1.0;
    const auto angles = AngleColumns(options_.columns);
    // Blank lines at the end are harmless; one inside the data is a row with no fields.
    std::size_t end = lines_.size();
    while (end > h.names_index + 1 && IsBlank(lines_[end - 1])) --end;

    GaitRecording rec;
    rec.time.reserve(end - h.names_index);
    for (const auto& a : angles) (rec.*a.out).reserve(end - h.names_index);
    std::string_view previous_time;
    std::size_t previous_index = 0;
    for (std::size_t i = h.names_index + 1; i < end; ++i) {
      const auto fields = Split(lines_[i]);
      const std::size_t count = IsBlank(lines_[i]) ? 0 : fields.size();
      if (count < width) {
        Fail({.what = "truncated row",
              .where = Where(i, count),
              .expected = fmt::format("{} fields, as in the column names on line {}", width,
                                      h.names_index + 1),
              .got = count == 0
                         ? "a blank line"
                         : fmt::format("{} fields, the last {}", count, Quote(fields[count - 1])),
              .hint = fmt::format("{} onward is missing; the file may have been cut off",
                                  ColumnLabel(h, count))});
      }
      if (count > width) {
        Fail({.what = "extra fields",
              .where = Where(i, width),
              .expected = fmt::format("{} fields, as in the column names on line {}", width,
                                      h.names_index + 1),
              .got = fmt::format("{} fields, the first extra {}", count, Quote(fields[width])),
              .hint =
                  format_ == Format::kCsv
                      ? "a trailing comma, a decimal comma or an unnamed column adds a field"
                      : "a column name is missing from the column-name line, or rows were joined"});
      }

      const double t = ParseField(h, fields[0], i, 0);
      if (!rec.time.empty() && !(t > rec.time.back())) {
        const bool repeated = t == rec.time.back();
        Fail({.what = repeated ? "time repeated" : "time goes backwards",
              .where = Where(i, 0),
              .expected =
                  fmt::format("a time after {} (line {})", previous_time, previous_index + 1),
              .got = Quote(fields[0]),
              .hint = "samples must be in time order without duplicates; joined trials or a "
                      "repeated row cause this"});
      }
      rec.time.push_back(t);
      previous_time = fields[0];
      previous_index = i;

      for (const std::size_t a : angle_order_) {
        const std::size_t c = angle_field_[a];
        const double v = ParseField(h, fields[c], i, c);
        CheckAngle(h, fields[c], v, i, c);
        (rec.*angles[a].out).push_back(v * to_rad);
      }
    }
    return rec;
  }

  std::string path_;
  Format format_;
  const GaitReadOptions& options_;
  std::string_view text_;
  std::vector<std::string_view> lines_;       // views into text_
  std::array<std::size_t, 4> angle_field_{};  // field index of each AngleColumns() entry
  std::array<std::size_t, 4> angle_order_{};  // AngleColumns() entries by field index
};

// The same for every format: enough samples over enough time for a gait cycle.
void CheckLength(const GaitRecording& rec, const GaitReadOptions& options,
                 const std::string& path) {
  const int min_samples = std::max(options.min_samples, kMinSamplesForRate);
  if (rec.size() < min_samples) {
    Fail(
        {.what = "too few samples",
         .where = path,
         .expected = fmt::format("at least {} samples (GaitReadOptions::min_samples)", min_samples),
         .got = fmt::format("{} sample{}", rec.size(), rec.size() == 1 ? "" : "s"),
         .hint = "a gait cycle of human walking takes about a second; record a longer trial"});
  }
  if (rec.duration() < options.min_duration_s) {
    Fail({.what = "recording too short",
          .where = path,
          .expected = fmt::format("at least {} s (GaitReadOptions::min_duration_s)",
                                  options.min_duration_s),
          .got = fmt::format("{} s, from t = {} to {} s", rec.duration(), rec.time.front(),
                             rec.time.back()),
          .hint = "a gait cycle of human walking takes about a second; record a longer trial"});
  }
  // Finite times can still span more than a double holds (-1e308 to 1e308), and a
  // span of a few subnormals gives an infinite rate: neither is a recording.
  const double rate = (rec.size() - 1) / rec.duration();
  if (!std::isfinite(rec.duration()) || !std::isfinite(rate)) {
    Fail({.what = "time span out of range",
          .where = path,
          .expected = "a span from the first to the last time, and a sample rate, that a "
                      "double can hold",
          .got = fmt::format("t = {} to {} s, {} samples", rec.time.front(), rec.time.back(),
                             rec.size()),
          .hint = "the times are corrupt or not in seconds"});
  }
}

// The extension picks the reader, for a file and for text alike.
Format FormatOf(const std::string& path) {
  const std::string ext = ToLower(std::filesystem::path(path).extension().string());
  if (ext == ".mot" || ext == ".sto") return Format::kOpenSim;
  if (ext == ".csv") return Format::kCsv;
  if (ext == ".bvh") return Format::kBvh;
  throw InputError({.what = "unknown gait file type",
                    .where = path,
                    .expected = "a .mot, .sto (OpenSim), .csv or .bvh (motion capture) file",
                    .got = ext.empty() ? "no extension" : Quote(ext),
                    .hint = "the extension picks the reader: .mot or .sto for OpenSim coordinate "
                            "files, .csv for comma-separated values, .bvh for BVH motion capture"});
}

// Brings the knees to Gait2392's convention, the one Retarget (eq. 1) reads. A
// BVH skeleton's knees come from its geometry, already in it.
void SetKneeConvention(GaitRecording& rec, Format format, const GaitReadOptions& options, const std::string& path) {
  KneeConvention& c = rec.knee_convention;
  if (format == Format::kBvh) {
    c = {KneeSign::kFlexionNegative, "skeleton geometry"};
    return;
  }
  c.decided_by = options.knee_sign == KneeSign::kDetect ? "detected" : "option";
  c.file_sign = options.knee_sign == KneeSign::kDetect
                    ? DetectKneeSign(rec.knee_angle_left, rec.knee_angle_right, path)
                    : options.knee_sign;
  if (c.file_sign != KneeSign::kFlexionPositive) return;
  for (auto* knee : {&rec.knee_angle_left, &rec.knee_angle_right})
    for (double& a : *knee) a = -a;
}

GaitRecording ParseText(std::string_view text, const std::string& path, Format format,
                        const GaitReadOptions& options) {
  text = WithoutBom(text);
  CheckNotEmpty(text, path, format);
  GaitRecording rec = format == Format::kBvh ? ParseBvhAngles(text, path, options.bvh_joints)
                                             : Reader(text, path, format, options).Parse();
  CheckLength(rec, options, path);
  SetKneeConvention(rec, format, options, path);
  rec.source = path;
  rec.format = FormatName(format);
  rec.sample_rate_hz = (rec.size() - 1) / rec.duration();
  return rec;
}

}  // namespace

GaitRecording ReadGait(const std::string& path, const GaitReadOptions& options) {
  const Format format = FormatOf(path);
  return ParseText(LoadText(path), path, format, options);
}

GaitRecording ParseGait(std::string_view text, const std::string& source,
                        const GaitReadOptions& options) {
  return ParseText(text, source, FormatOf(source), options);
}

}  // namespace bipedgen::runtime
