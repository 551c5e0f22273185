#include <bipedgen/runtime/gait_io.h>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <bipedgen/model/input_error.h>
#include "tests/support/temp_dir.h"
#include "tests/support/recording_text.h"

namespace bipedgen::runtime {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr double kDeg = std::numbers::pi / 180.0;

std::string RealMotPath() {
  return std::string(BIPEDGEN_SOURCE_DIR) + "/data/gait/subject01_walk1_ik.mot";
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Each test writes its files into its own directory, removed afterwards.
class GaitIoTest : public test_support::TempDirTest {
 protected:
  GaitIoTest() : TempDirTest("bipedgen_gait_io") {}
};

// A small OpenSim file: lines 1-4 header (inDegrees=yes on line 3, endheader on
// line 4), line 5 the column names, rows from line 6; angle columns are 3 to 6.
constexpr char kMotHeader[] =
    "Coordinates\n"
    "version=1\n"
    "inDegrees=yes\n"
    "endheader\n"
    "time\tpelvis_tilt\thip_flexion_r\tknee_angle_r\thip_flexion_l\tknee_angle_l\n";
// Rows at t = 0.0, 0.1, 0.2 s; as lines 6, 7, 8 when written in this order.
constexpr char kRow0[] = "0.00\t1.0\t20.0\t-10.0\t-5.0\t-30.0\n";
constexpr char kRow1[] = "0.10\t1.1\t21.0\t-11.0\t-6.0\t-31.0\n";
constexpr char kRow2[] = "0.20\t1.2\t22.0\t-12.0\t-7.0\t-32.0\n";

// Small files are fine for the row checks; the length checks get their own tests.
// Short files, their knee values as written (too few to tell a convention).
GaitReadOptions Lenient() {
  GaitReadOptions o;
  o.min_samples = 2;
  o.min_duration_s = 0.0;
  o.knee_sign = KneeSign::kFlexionNegative;
  return o;
}

// Reads `path` expecting an InputError; returns it for the caller's checks.
InputError ExpectError(const std::string& path, const GaitReadOptions& options = Lenient()) {
  try {
    ReadGait(path, options);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for " << path;
  return InputError({});
}

// The message names the file, the place (when given) and the offending text.
void ExpectMessage(const InputError& e, const std::string& file_and_place, const std::string& got) {
  EXPECT_THAT(e.what(), HasSubstr(file_and_place));
  EXPECT_THAT(e.what(), HasSubstr(got));
  EXPECT_THAT(e.parts().got, HasSubstr(got));
  EXPECT_FALSE(e.parts().hint.empty()) << e.what();
}

void ExpectSameRecording(const GaitRecording& a, const GaitRecording& b, double tol) {
  ASSERT_EQ(a.size(), b.size());
  for (int i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a.time[i], b.time[i], tol) << i;
    EXPECT_NEAR(a.hip_flexion_left[i], b.hip_flexion_left[i], tol) << i;
    EXPECT_NEAR(a.hip_flexion_right[i], b.hip_flexion_right[i], tol) << i;
    EXPECT_NEAR(a.knee_angle_left[i], b.knee_angle_left[i], tol) << i;
    EXPECT_NEAR(a.knee_angle_right[i], b.knee_angle_right[i], tol) << i;
  }
  EXPECT_NEAR(a.sample_rate_hz, b.sample_rate_hz, 1e-9);
}

// --- the shipped recording ---------------------------------------------------

TEST_F(GaitIoTest, ReadsTheRealRecording) {
  const GaitRecording g = ReadGait(RealMotPath());
  EXPECT_EQ(g.source, RealMotPath());
  EXPECT_EQ(g.format, "opensim");
  ASSERT_EQ(g.size(), 211);
  EXPECT_EQ(g.time.front(), 0.5);
  EXPECT_EQ(g.time.back(), 4.0);
  EXPECT_NEAR(g.duration(), 3.5, 1e-12);
  EXPECT_NEAR(g.sample_rate_hz, 60.0, 1e-9);
  for (const auto* v :
       {&g.hip_flexion_left, &g.hip_flexion_right, &g.knee_angle_left, &g.knee_angle_right})
    ASSERT_EQ(static_cast<int>(v->size()), 211);

  // Values as printed in the file (line 12 and line 222), in degrees.
  EXPECT_DOUBLE_EQ(g.hip_flexion_right.front(), 19.18693645 * kDeg);
  EXPECT_DOUBLE_EQ(g.knee_angle_right.front(), -19.85408256 * kDeg);
  EXPECT_DOUBLE_EQ(g.hip_flexion_left.front(), -14.47826053 * kDeg);
  EXPECT_DOUBLE_EQ(g.knee_angle_left.front(), -2.47813691 * kDeg);
  EXPECT_DOUBLE_EQ(g.hip_flexion_right.back(), 12.76373951 * kDeg);
  EXPECT_DOUBLE_EQ(g.knee_angle_right.back(), -69.16987050 * kDeg);
  EXPECT_DOUBLE_EQ(g.hip_flexion_left.back(), 0.22072200 * kDeg);
  EXPECT_DOUBLE_EQ(g.knee_angle_left.back(), -12.83414764 * kDeg);

  for (int i = 0; i < g.size(); ++i) {
    for (const double a : {g.hip_flexion_left[i], g.hip_flexion_right[i], g.knee_angle_left[i],
                           g.knee_angle_right[i]}) {
      EXPECT_TRUE(std::isfinite(a));
      EXPECT_LE(std::abs(a), std::numbers::pi) << "sample " << i;
    }
    if (i > 0) {
      EXPECT_GT(g.time[i], g.time[i - 1]);
    }
  }
}

// --- the knee convention --------------------------------------------------------

// The real recording with its knee columns negated: Rajagopal's convention.
std::string RajagopalText() { return test_support::NegateColumns(ReadText(RealMotPath()), "knee_angle_"); }

TEST_F(GaitIoTest, KneeConventionIsDetectedAndBroughtToGait2392s) {
  const GaitRecording gait2392 = ReadGait(RealMotPath());
  EXPECT_EQ(gait2392.knee_convention.file_sign, KneeSign::kFlexionNegative);
  EXPECT_EQ(gait2392.knee_convention.decided_by, "detected");
  const GaitRecording rajagopal = ReadGait(Write("rajagopal.mot", RajagopalText()));
  EXPECT_EQ(rajagopal.knee_convention.file_sign, KneeSign::kFlexionPositive);
  EXPECT_EQ(rajagopal.knee_convention.decided_by, "detected");
  // Read back in the one convention: the same recording as the original.
  ExpectSameRecording(rajagopal, gait2392, 0.0);
}

TEST_F(GaitIoTest, KneeConventionOptionOverridesTheDetection) {
  GaitReadOptions options;
  options.knee_sign = KneeSign::kFlexionPositive;
  const GaitRecording g = ReadGait(RealMotPath(), options);
  EXPECT_EQ(g.knee_convention.file_sign, KneeSign::kFlexionPositive);
  EXPECT_EQ(g.knee_convention.decided_by, "option");
  EXPECT_DOUBLE_EQ(g.knee_angle_right.back(), 69.16987050 * kDeg);  // the file's -69.17 deg, negated
}

TEST_F(GaitIoTest, KneesThatDoNotFlexClearlyOneWayAreRefused) {
  std::string rows;
  for (int i = 0; i < 40; ++i)  // knees swinging +-20 deg: no walking knee
    rows += fmt::format("{:.2f}\t0\t10\t{:.3f}\t-10\t{:.3f}\n", 0.025 * i, 20 * std::sin(i * 0.3),
                        -20 * std::sin(i * 0.3));
  GaitReadOptions options;
  options.min_samples = 2;
  InputError e = ExpectError(Write("unclear.mot", std::string(kMotHeader) + rows), options);
  EXPECT_EQ(e.parts().what, "the knee convention cannot be told from the data");
  EXPECT_THAT(e.parts().hint, HasSubstr("--knee-sign"));
  ExpectMessage(e, "unclear.mot", "knee_angle L -20.0..+19.9 deg, R -19.9..+20.0 deg");

  rows.clear();
  for (int i = 0; i < 40; ++i)  // the right knee flexes positive, the left negative
    rows += fmt::format("{:.2f}\t0\t10\t{:.3f}\t-10\t{:.3f}\n", 0.025 * i, 30 + 30 * std::sin(i * 0.3),
                        -30 - 30 * std::sin(i * 0.3));
  e = ExpectError(Write("opposed.mot", std::string(kMotHeader) + rows), options);
  EXPECT_EQ(e.parts().what, "the knees flex in opposite directions");
  // Told, the reader takes the file as it says.
  options.knee_sign = KneeSign::kFlexionNegative;
  EXPECT_EQ(ReadGait(Write("told.mot", std::string(kMotHeader) + rows), options).size(), 40);
}

// ParseGait is ReadGait without the file: the same recording, named as told,
// the format picked by that name's extension, a byte-order mark skipped.
TEST_F(GaitIoTest, ParseGaitReadsTextAsReadGaitReadsTheFile) {
  const GaitRecording file = ReadGait(RealMotPath());
  const GaitRecording text = ParseGait("\xEF\xBB\xBF" + ReadText(RealMotPath()), "walk.sto");
  EXPECT_EQ(text.source, "walk.sto");
  EXPECT_EQ(text.format, "opensim");
  ExpectSameRecording(text, file, 0.0);

  try {
    ParseGait(ReadText(RealMotPath()), "walk.csv");
    ADD_FAILURE() << "an OpenSim file read as CSV";
  } catch (const InputError& e) {
    ExpectMessage(e, "walk.csv:1:1", "\"Coordinates\"");
  }
  try {
    ParseGait("time\n", "walk.txt");
    ADD_FAILURE() << "no InputError for .txt";
  } catch (const InputError& e) {
    EXPECT_EQ(e.parts().what, "unknown gait file type");
  }
}

// A CSV written from the parsed .mot (as a user would export it) reads back.
TEST_F(GaitIoTest, CsvRoundTripInDegreesAndRadians) {
  const GaitRecording mot = ReadGait(RealMotPath());
  for (const AngleUnit unit : {AngleUnit::kDegrees, AngleUnit::kRadians}) {
    const double scale = unit == AngleUnit::kDegrees ? 1.0 / kDeg : 1.0;
    // Columns in another order than the .mot, spaces around names and values.
    std::string csv = "time, knee_angle_r, hip_flexion_r ,knee_angle_l,hip_flexion_l,pelvis_tilt\n";
    for (int i = 0; i < mot.size(); ++i) {
      csv += fmt::format("{}, {},{} ,{},{},0.5\n", mot.time[i], mot.knee_angle_right[i] * scale,
                         mot.hip_flexion_right[i] * scale, mot.knee_angle_left[i] * scale,
                         mot.hip_flexion_left[i] * scale);
    }
    csv += "\n\n";  // trailing blank lines are fine
    GaitReadOptions options;
    options.csv_angle_unit = unit;
    const GaitRecording back =
        ReadGait(Write(unit == AngleUnit::kDegrees ? "deg.csv" : "rad.csv", csv), options);
    EXPECT_EQ(back.format, "csv");
    ExpectSameRecording(back, mot, 1e-12);
  }
}

// OpenSim's own .sto files use the same layout; space separation and CRLF work.
TEST_F(GaitIoTest, StoWithSpacesAndCrlfReadsTheSame) {
  std::string text = ReadText(RealMotPath());
  std::replace(text.begin(), text.end(), '\t', ' ');
  std::string crlf;
  for (const char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  crlf += "\r\n";
  const GaitRecording sto = ReadGait(Write("walk.sto", crlf));
  const GaitRecording mot = ReadGait(RealMotPath());
  EXPECT_EQ(sto.format, "opensim");
  ExpectSameRecording(sto, mot, 0.0);
}

TEST_F(GaitIoTest, RadiansFileIsNotConverted) {
  std::string text =
      std::string(kMotHeader) + "0.0 0 0.5 -0.25 0.125 -1.0\n0.1 0 0.5 -0.25 0.125 3.0\n";
  text.replace(text.find("inDegrees=yes"), 13, "inDegrees=no");
  const GaitRecording g = ReadGait(Write("rad.mot", text), Lenient());
  ASSERT_EQ(g.size(), 2);
  EXPECT_EQ(g.hip_flexion_right[0], 0.5);
  EXPECT_EQ(g.knee_angle_left[1], 3.0);
  EXPECT_NEAR(g.sample_rate_hz, 10.0, 1e-12);
}

TEST_F(GaitIoTest, RenamedColumnsAreFoundByOption) {
  const std::string csv = "time,HipR,KneeR,HipL,KneeL\n0,1,2,3,4\n0.5,1,2,3,4\n";
  GaitReadOptions options = Lenient();
  options.columns = {.hip_flexion_left = "HipL",
                     .hip_flexion_right = "HipR",
                     .knee_angle_left = "KneeL",
                     .knee_angle_right = "KneeR"};
  const GaitRecording g = ReadGait(Write("renamed.csv", csv), options);
  EXPECT_DOUBLE_EQ(g.hip_flexion_right[0], 1 * kDeg);
  EXPECT_DOUBLE_EQ(g.knee_angle_left[1], 4 * kDeg);
}

// --- malformed inputs ----------------------------------------------------------

TEST_F(GaitIoTest, MissingFile) {
  const std::string path = (dir_ / "nowhere.mot").string();
  const InputError e = ExpectError(path);
  ExpectMessage(e, "nowhere.mot", "no such file");
  EXPECT_THAT(e.what(), HasSubstr("file not found"));
}

TEST_F(GaitIoTest, DirectoryIsNotAFile) {
  fs::create_directories(dir_ / "trial.mot");
  ExpectMessage(ExpectError((dir_ / "trial.mot").string()), "trial.mot", "a directory");
}

// A FIFO would block the reader, a device be read until memory runs out.
TEST_F(GaitIoTest, FifoIsNotARegularFileAndIsNotOpenedForReading) {
  const fs::path fifo = dir_ / "pipe.mot";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const InputError e = ExpectError(fifo.string());
  EXPECT_EQ(e.parts().what, "not a regular file");
  ExpectMessage(e, "pipe.mot", "a special file (a FIFO)");
}

TEST_F(GaitIoTest, FileBeyondTheSizeLimitIsRefusedUnread) {
  const std::string path = Write("huge.mot", std::string(kMotHeader) + kRow0);
  fs::resize_file(path, (std::uintmax_t{256} << 20) + 1);  // sparse: nothing to read
  const InputError e = ExpectError(path);
  EXPECT_EQ(e.parts().what, "gait file too large");
  EXPECT_EQ(e.parts().expected, "a recording of at most 256 MiB");
  ExpectMessage(e, "huge.mot", "268435457 bytes or more");
}

// Quoted text from the file shows control characters and bytes that are not
// UTF-8 escaped, never raw (a terminal would obey an escape sequence).
TEST_F(GaitIoTest, ControlAndInvalidBytesInQuotedTextAreEscaped) {
  InputError e = ExpectError(Write("esc.mot", std::string(kMotHeader) + kRow0 + "0.10\t1.1\t1\x1B[31m\t-11.0\t-6.0\t-31.0\n"));
  ExpectMessage(e, "esc.mot:7:3", "\"1\\x1B[31m\"");
  e = ExpectError(Write("latin.mot", std::string(kMotHeader) + kRow0 + "0.10\t1.1\t1\xE9\t-11.0\t-6.0\t-31.0\n"));
  ExpectMessage(e, "latin.mot:7:3", "\"1\\xE9\"");
  EXPECT_EQ(std::string(e.what()).find('\xE9'), std::string::npos) << e.what();
  // UTF-8 text is kept as it is.
  e = ExpectError(Write("utf8.mot", std::string(kMotHeader) + kRow0 + "0.10\t1.1\t1\xC3\xA9\t-11.0\t-6.0\t-31.0\n"));
  ExpectMessage(e, "utf8.mot:7:3", "\"1\xC3\xA9\"");
}

TEST_F(GaitIoTest, UnknownExtension) {
  const InputError e = ExpectError(Write("walk.txt", std::string(kMotHeader) + kRow0 + kRow1));
  ExpectMessage(e, "walk.txt", "\".txt\"");
  EXPECT_THAT(e.parts().hint, HasSubstr(".mot"));
  EXPECT_THAT(e.parts().hint, HasSubstr(".sto"));
  EXPECT_THAT(e.parts().hint, HasSubstr(".csv"));
}

TEST_F(GaitIoTest, EmptyFile) {
  ExpectMessage(ExpectError(Write("empty.mot", "")), "empty.mot", "0 bytes");
  ExpectMessage(ExpectError(Write("blank.csv", "\n \r\n\n")), "blank.csv", "3 blank lines");
}

TEST_F(GaitIoTest, MissingEndheader) {
  std::string text = std::string(kMotHeader) + kRow0 + kRow1;
  text.erase(text.find("endheader\n"), 10);
  const InputError e = ExpectError(Write("noend.mot", text));
  ExpectMessage(e, "noend.mot:6", "end of file after 6 lines");
  EXPECT_THAT(e.what(), HasSubstr("missing endheader"));
  EXPECT_THAT(e.parts().hint, HasSubstr("line 4 looks like the column names"));
}

TEST_F(GaitIoTest, EndheaderIsCaseSensitive) {
  std::string text = std::string(kMotHeader) + kRow0 + kRow1;
  text.replace(text.find("endheader"), 9, "EndHeader");
  const InputError e = ExpectError(Write("case.mot", text));
  EXPECT_THAT(e.what(), HasSubstr("missing endheader"));
  EXPECT_THAT(e.parts().hint, HasSubstr("line 4 says \"EndHeader\""));
}

TEST_F(GaitIoTest, MissingInDegrees) {
  std::string text = std::string(kMotHeader) + kRow0 + kRow1;
  text.erase(text.find("inDegrees=yes\n"), 14);
  const InputError e = ExpectError(Write("nounit.mot", text));
  ExpectMessage(e, "nounit.mot:3", "no inDegrees line in the 2 header lines");
  EXPECT_THAT(e.parts().hint, HasSubstr("inDegrees=yes"));
}

TEST_F(GaitIoTest, BadInDegreesValue) {
  std::string text = std::string(kMotHeader) + kRow0 + kRow1;
  text.replace(text.find("inDegrees=yes"), 13, "inDegrees=true");
  ExpectMessage(ExpectError(Write("unit.mot", text)), "unit.mot:3", "\"true\"");
}

TEST_F(GaitIoTest, MissingColumn) {
  std::string text = std::string(kMotHeader) + kRow0 + kRow1;
  text.replace(text.find("knee_angle_l"), 12, "knee_flex_l");
  const InputError e = ExpectError(Write("nocol.mot", text));
  ExpectMessage(e, "nocol.mot:5",
                "time, pelvis_tilt, hip_flexion_r, knee_angle_r, hip_flexion_l, knee_flex_l");
  EXPECT_THAT(e.what(), HasSubstr("missing column knee_angle_l"));
  EXPECT_THAT(e.parts().hint, HasSubstr("columns.knee_angle_left"));
}

TEST_F(GaitIoTest, MissingColumnListIsShortened) {
  std::string names = "time";
  std::string row = "0";
  for (int i = 0; i < 40; ++i) {
    names += fmt::format(",marker_{}", i);
    row += ",0";
  }
  const InputError e = ExpectError(Write("wide.csv", names + "\n" + row + "\n"));
  ExpectMessage(e, "wide.csv:1", "time, marker_0, marker_1");
  EXPECT_THAT(e.parts().got, HasSubstr("... (41 columns)"));
  EXPECT_LT(e.parts().got.size(), 120u);
}

TEST_F(GaitIoTest, MissingColumnWithOtherCaseIsHinted) {
  const std::string csv = "time,Hip_Flexion_R,knee_angle_r,hip_flexion_l,knee_angle_l\n0,1,2,3,4\n";
  const InputError e = ExpectError(Write("case.csv", csv));
  EXPECT_THAT(e.what(), HasSubstr("missing column hip_flexion_r"));
  EXPECT_THAT(e.parts().hint, HasSubstr("case-sensitive"));
}

TEST_F(GaitIoTest, FirstColumnMustBeTime) {
  const std::string csv = "t,hip_flexion_r,knee_angle_r,hip_flexion_l,knee_angle_l\n0,1,2,3,4\n";
  ExpectMessage(ExpectError(Write("t.csv", csv)), "t.csv:1:1", "\"t\"");
}

TEST_F(GaitIoTest, MissingColumnNameLine) {
  std::string text = std::string(kMotHeader) + kRow0 + kRow1;
  text.erase(text.find("time\t"), text.find(kRow0) - text.find("time\t"));
  const InputError e = ExpectError(Write("nonames.mot", text));
  ExpectMessage(e, "nonames.mot:5:1", "\"0.00\"");
  EXPECT_THAT(e.parts().hint, HasSubstr("column-name line is missing"));
}

TEST_F(GaitIoTest, NoColumnNamesAfterEndheader) {
  const std::string text = "Coordinates\ninDegrees=yes\nendheader\n\n";
  const InputError e = ExpectError(Write("header_only.mot", text));
  ExpectMessage(e, "header_only.mot:3", "end of file");
  EXPECT_THAT(e.what(), HasSubstr("no column names after endheader"));
}

TEST_F(GaitIoTest, TabSeparatedCsvIsHinted) {
  const std::string csv =
      "time\thip_flexion_r\tknee_angle_r\thip_flexion_l\tknee_angle_l\n0\t1\t2\t3\t4\n";
  const InputError e = ExpectError(Write("tabs.csv", csv));
  ExpectMessage(e, "tabs.csv:1:1", "\"time\thip_flexion_r");
  EXPECT_THAT(e.parts().hint, HasSubstr("is it a .mot/.sto file?"));
}

TEST_F(GaitIoTest, DuplicateColumn) {
  const std::string csv =
      "time,hip_flexion_r,knee_angle_r,hip_flexion_l,knee_angle_l,hip_flexion_r\n0,1,2,3,4,5\n";
  const InputError e = ExpectError(Write("dup.csv", csv));
  ExpectMessage(e, "dup.csv:1:6", "columns 2 and 6");
}

TEST_F(GaitIoTest, NonNumericField) {
  const std::string text =
      std::string(kMotHeader) + kRow0 + "0.10\t1.1\t1.5abc\t-11.0\t-6.0\t-31.0\n";
  const InputError e = ExpectError(Write("text.mot", text));
  ExpectMessage(e, "text.mot:7:3", "\"1.5abc\"");
  EXPECT_THAT(e.what(), HasSubstr("column 3 (hip_flexion_r)"));
}

TEST_F(GaitIoTest, EmptyCsvFieldIsNonNumeric) {
  const std::string csv = "time,hip_flexion_r,knee_angle_r,hip_flexion_l,knee_angle_l\n0,1,,3,4\n";
  const InputError e = ExpectError(Write("gap.csv", csv));
  ExpectMessage(e, "gap.csv:2:3", "\"\"");
  EXPECT_THAT(e.what(), HasSubstr("non-numeric field in column 3 (knee_angle_r)"));
}

TEST_F(GaitIoTest, LongOffendingTextIsShortened) {
  const std::string junk(200, 'x');
  const std::string text =
      std::string(kMotHeader) + kRow0 + "0.10\t1.1\t" + junk + "\t-11.0\t-6.0\t-31.0\n";
  const InputError e = ExpectError(Write("long.mot", text));
  EXPECT_THAT(e.parts().got, HasSubstr("xxx..."));
  EXPECT_LE(e.parts().got.size(), 42u);
}

TEST_F(GaitIoTest, NanIsNotFinite) {
  const std::string text = std::string(kMotHeader) + kRow0 + "0.10\t1.1\t21.0\tnan\t-6.0\t-31.0\n";
  const InputError e = ExpectError(Write("nan.mot", text));
  ExpectMessage(e, "nan.mot:7:4", "\"nan\"");
  EXPECT_THAT(e.what(), HasSubstr("not a finite number in column 4 (knee_angle_r)"));
}

TEST_F(GaitIoTest, InfIsNotFinite) {
  const std::string csv =
      "time,hip_flexion_r,knee_angle_r,hip_flexion_l,knee_angle_l\n0,1,2,3,4\n0.1,1,2,-inf,4\n";
  const InputError e = ExpectError(Write("inf.csv", csv));
  ExpectMessage(e, "inf.csv:3:4", "\"-inf\"");
  EXPECT_THAT(e.what(), HasSubstr("not a finite number in column 4 (hip_flexion_l)"));
}

TEST_F(GaitIoTest, NanInTimeIsNotFinite) {
  const std::string text = std::string(kMotHeader) + kRow0 + "NaN\t1.1\t21.0\t-11.0\t-6.0\t-31.0\n";
  ExpectMessage(ExpectError(Write("nantime.mot", text)), "nantime.mot:7:1", "\"NaN\"");
}

TEST_F(GaitIoTest, TruncatedRow) {
  const std::string text = std::string(kMotHeader) + kRow0 + "0.10\t1.1\t21.0\t-11.0\n" + kRow2;
  const InputError e = ExpectError(Write("cut.mot", text));
  ExpectMessage(e, "cut.mot:7:5", "4 fields, the last \"-11.0\"");
  EXPECT_THAT(e.what(), HasSubstr("truncated row"));
  EXPECT_THAT(e.parts().expected, HasSubstr("6 fields"));
  EXPECT_THAT(e.parts().hint, HasSubstr("column 5 (hip_flexion_l)"));
}

TEST_F(GaitIoTest, BlankLineInsideTheDataIsATruncatedRow) {
  const std::string text = std::string(kMotHeader) + kRow0 + "\n" + kRow2;
  ExpectMessage(ExpectError(Write("hole.mot", text)), "hole.mot:7:1", "a blank line");
}

TEST_F(GaitIoTest, ExtraField) {
  const std::string text =
      std::string(kMotHeader) + kRow0 + "0.10\t1.1\t21.0\t-11.0\t-6.0\t-31.0\t99.5\n";
  const InputError e = ExpectError(Write("extra.mot", text));
  ExpectMessage(e, "extra.mot:7:7", "\"99.5\"");
  EXPECT_THAT(e.what(), HasSubstr("extra fields"));
}

TEST_F(GaitIoTest, TrailingCommaIsAnExtraField) {
  const std::string csv =
      "time,hip_flexion_r,knee_angle_r,hip_flexion_l,knee_angle_l\n0,1,2,3,4,\n";
  const InputError e = ExpectError(Write("comma.csv", csv));
  ExpectMessage(e, "comma.csv:2:6", "6 fields");
  EXPECT_THAT(e.parts().hint, HasSubstr("trailing comma"));
}

TEST_F(GaitIoTest, TimeGoesBackwards) {
  const std::string text = std::string(kMotHeader) + kRow0 + kRow2 + kRow1;
  const InputError e = ExpectError(Write("back.mot", text));
  ExpectMessage(e, "back.mot:8:1", "\"0.10\"");
  EXPECT_THAT(e.what(), HasSubstr("time goes backwards"));
  EXPECT_THAT(e.parts().expected, HasSubstr("after 0.20 (line 7)"));
}

TEST_F(GaitIoTest, TimeRepeated) {
  const std::string text = std::string(kMotHeader) + kRow0 + kRow1 + kRow1;
  const InputError e = ExpectError(Write("same.mot", text));
  ExpectMessage(e, "same.mot:8:1", "\"0.10\"");
  EXPECT_THAT(e.what(), HasSubstr("time repeated"));
  EXPECT_THAT(e.parts().expected, HasSubstr("after 0.10 (line 7)"));
}

TEST_F(GaitIoTest, TooFewSamples) {
  const std::string text = std::string(kMotHeader) + kRow0 + kRow1 + kRow2;
  const InputError e = ExpectError(Write("few.mot", text), GaitReadOptions{});
  ExpectMessage(e, "few.mot", "3 samples");
  EXPECT_THAT(e.parts().expected, HasSubstr("at least 30 samples"));
}

TEST_F(GaitIoTest, OneSampleIsTooFewEvenWhenAllowed) {
  GaitReadOptions options = Lenient();
  options.min_samples = 0;
  const InputError e = ExpectError(Write("one.mot", std::string(kMotHeader) + kRow0), options);
  ExpectMessage(e, "one.mot", "1 sample");
}

TEST_F(GaitIoTest, TooShortDuration) {
  const std::string text = std::string(kMotHeader) + kRow0 + kRow1 + kRow2;
  GaitReadOptions options;
  options.min_samples = 3;
  const InputError e = ExpectError(Write("short.mot", text), options);
  ExpectMessage(e, "short.mot", "0.2 s, from t = 0 to 0.2 s");
  EXPECT_THAT(e.parts().expected, HasSubstr("at least 0.8 s"));
}

// Every time finite and increasing, but their span beyond a double: the duration was
// infinite and the rate 0 (found while checking the fuzzers' promises, fuzz/gait_check.h).
TEST_F(GaitIoTest, TimeSpanBeyondADouble) {
  std::string text = std::string(kMotHeader);
  for (int i = 0; i <= 30; ++i)
    text += fmt::format("{:.17g}\t1\t2\t3\t4\t5\n", (-1.5 + 0.1 * i) * 1e308);
  const InputError e = ExpectError(Write("huge.mot", text), GaitReadOptions{});
  EXPECT_EQ(e.parts().what, "time span out of range");
  ExpectMessage(e, "huge.mot", "31 samples");
  EXPECT_THAT(e.parts().got, HasSubstr("t = -1.5e+308 to 1.5"));
}

// A span of subnormals with the options' minimum duration at 0: the rate was infinite.
TEST_F(GaitIoTest, SampleRateBeyondADouble) {
  const std::string text = std::string(kMotHeader) + "0\t1\t2\t3\t4\t5\n" +
                           "4.9e-324\t1\t2\t3\t4\t5\n";
  const InputError e = ExpectError(Write("tiny.mot", text));
  EXPECT_EQ(e.parts().what, "time span out of range");
  ExpectMessage(e, "tiny.mot", "2 samples");
}

TEST_F(GaitIoTest, AngleBeyond180Degrees) {
  const std::string text = std::string(kMotHeader) + kRow0 + "0.10\t1.1\t21.0\t-11.0\t-6.0\t181\n";
  const InputError e = ExpectError(Write("wrap.mot", text));
  ExpectMessage(e, "wrap.mot:7:6", "\"181\"");
  EXPECT_THAT(e.what(), HasSubstr("angle out of range in column 6 (knee_angle_l)"));
  EXPECT_THAT(e.parts().expected, HasSubstr("180 degrees"));
}

TEST_F(GaitIoTest, Exactly180DegreesIsAccepted) {
  const std::string text =
      std::string(kMotHeader) + kRow0 + "0.10\t1.1\t21.0\t-11.0\t-180\t180.0\n";
  const GaitRecording g = ReadGait(Write("edge.mot", text), Lenient());
  EXPECT_DOUBLE_EQ(g.knee_angle_left[1], std::numbers::pi);
}

TEST_F(GaitIoTest, DegreesReadAsRadiansAreOutOfRange) {
  const std::string csv =
      "time,hip_flexion_r,knee_angle_r,hip_flexion_l,knee_angle_l\n0,0.1,0.2,0.3,0.4\n0.1,20,0.2,0."
      "3,0.4\n";
  GaitReadOptions options = Lenient();
  options.csv_angle_unit = AngleUnit::kRadians;
  const InputError e = ExpectError(Write("rad.csv", csv), options);
  ExpectMessage(e, "rad.csv:3:2", "\"20\"");
  EXPECT_THAT(e.parts().expected, HasSubstr("pi radians"));
  EXPECT_THAT(e.parts().hint, HasSubstr("kDegrees"));
}

TEST_F(GaitIoTest, UnusedColumnsAreNotParsed) {
  const std::string text =
      std::string(kMotHeader) + "0.00\tn/a\t20.0\t-10.0\t-5.0\t-30.0\n" + kRow1;
  EXPECT_EQ(ReadGait(Write("unused.mot", text), Lenient()).size(), 2);
}

}  // namespace
}  // namespace bipedgen::runtime
