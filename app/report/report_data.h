// What the report shows, as data: the run's tables and summaries, the robot's
// names and feet, and the figures, each a list of datasets that name the CSV
// columns they plot (with the unit conversion) rather than copies of numbers,
// so the page's JavaScript only draws and a test can check every figure
// against the CSV without a browser.
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/report/column_table.h"

namespace bipedgen::app::report {

inline constexpr int kJoints = 12;  // q order: thL1..thL6, thR1..thR6

struct FootSize {
  double length = 0.0;  // sole rectangle along x [m]
  double width = 0.0;   // along y [m]
};

struct RobotInfo {
  std::string name;
  std::string urdf_path;
  std::array<std::string, kJoints> joint_names;  // the URDF's, in q order
  std::array<FootSize, 2> foot;                  // L, R
};

struct ReportInputs {
  ColumnTable run;                         // the run's analysis.csv
  nlohmann::ordered_json summary;          // its analysis.json
  std::optional<ColumnTable> unbalanced;   // the same gait without sway (th2 = th6 = 0): fig. 5 and 7a
  std::optional<nlohmann::ordered_json> solver;  // solver.json of an optimize run
  RobotInfo robot;
  std::string origin;                // how the run was obtained, for the page's header
  std::string generator;             // "bipedgen <version>"
  std::vector<std::string> notes;    // shown on the page (for example why a figure is missing)
};

// The analysis.csv columns the page reads (figures and animation).
std::vector<std::string> RequiredRunColumns();
// The columns of the unbalanced analysis it reads (fig. 5 and 7a).
std::vector<std::string> RequiredUnbalancedColumns();

// A foot standing on the ground: one per contact interval of each foot, the
// sole rectangle's centre (S) and heading in O, taken where that foot is the
// support leg (it does not move in O there), else mid-interval.
struct Foothold {
  int leg = 0;  // 0 L, 1 R
  double t_begin = 0, t_end = 0;  // [s]
  double x = 0, y = 0;            // O_S [m]
  double yaw = 0;                 // th1 of the leg [rad] (the body does not rotate)
};
std::vector<Foothold> Footholds(const ColumnTable& run);

// Double-support windows as time intervals, each widened by half a sample
// interval on both sides (so a one-sample window is visible when shaded).
std::vector<std::pair<double, double>> DoubleSupportIntervals(const ColumnTable& table);

// The figures, in page order. Each: {id, group, title, kind ("time", "path",
// "plane", "iterations"), x/y (and y2) axis labels, datasets, markers}; a
// dataset either references columns ({table, x, y, sx, sy, oy}: plotted
// point = (sx * x, oy + sy * y)) or carries its points.
nlohmann::ordered_json FigureSpecs(const ReportInputs& in);

// Everything the page's script reads: meta, summary rows, robot, footholds,
// double-support intervals, the tables (every column, as numbers) and the figures.
nlohmann::ordered_json PageData(const ReportInputs& in);

}  // namespace bipedgen::app::report
