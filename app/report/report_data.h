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

#include <bipedgen/app/report/column_table.h>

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

// bipedgen simulate's result for the run: the physics section of the page.
struct SimulationRun {
  ColumnTable table;               // sim.csv: one row per simulated plan sample, up to the fall
  nlohmann::ordered_json summary;  // sim.json: the verdict and its evidence
  std::string summary_source;      // sim.json's path, for messages
};

struct ReportInputs {
  ColumnTable run;                         // the run's analysis.csv
  nlohmann::ordered_json summary;          // its analysis.json
  std::optional<ColumnTable> unbalanced;   // the same gait without sway (th2 = th6 = 0): fig. 5 and 7a
  std::optional<nlohmann::ordered_json> solver;  // solver.json of an optimize run
  std::optional<SimulationRun> sim;        // sim.csv and sim.json, if bipedgen simulate ran on the run
  RobotInfo robot;
  std::string origin;                // how the run was obtained, for the page's header
  std::string generator;             // "bipedgen <version>"
  std::vector<std::string> notes;    // shown on the page (for example why a figure is missing)
};

// The analysis.csv columns the page reads (figures and animation).
std::vector<std::string> RequiredRunColumns();
// The columns of the unbalanced analysis it reads (fig. 5 and 7a).
std::vector<std::string> RequiredUnbalancedColumns();

// "eq5" or "eq6": the ZMP form the run's margins use (analysis.json's sway.zmp_form).
std::string ZmpForm(const nlohmann::ordered_json& summary);

// The sim.csv columns the page reads, for the robot's joints (URDF names, q order).
std::vector<std::string> RequiredSimColumns(const RobotInfo& robot);
// Throws InputError naming sim.csv or sim.json (and the column or key) when
// they are not bipedgen simulate's files for this robot: a missing column, a
// cop_valid or contact flag other than 0 or 1, a missing or mistyped key the
// page reads, other joints than the robot's, a row count sim.json does not state.
void CheckSimulation(const SimulationRun& sim, const RobotInfo& robot);
// The page's group of the simulation's figures and verdict card.
inline constexpr const char* kSimGroup = "Physics (MuJoCo)";
// The verdict card: {group, title, verdict, headline, rows: [[name, text]...]}
// from sim.json (after CheckSimulation).
nlohmann::ordered_json SimulationCard(const SimulationRun& sim);
// Empty when the simulation replayed this run (its sample times and planned
// ZMP are the first rows of analysis.csv's), else why not, for a note.
std::string SimulationMismatch(const SimulationRun& sim, const ColumnTable& run, const nlohmann::ordered_json& summary);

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
// "plane", "iterations"), x/y (and y2) axis labels, datasets, markers, and for
// the simulation's time plots fall_s and x_max}; a dataset either references
// columns ({table, x, y, sx, sy, oy}: plotted point = (sx * x, oy + sy * y);
// with mask, none where that column is 0) or carries its points.
nlohmann::ordered_json FigureSpecs(const ReportInputs& in);

// Everything the page's script reads: meta, summary rows, robot, footholds,
// double-support intervals, the tables (every column, as numbers) and the
// figures; with a simulation also the "sim" table and the verdict card ("sim").
// Without one the data are exactly what they were before simulations existed.
nlohmann::ordered_json PageData(const ReportInputs& in);

}  // namespace bipedgen::app::report
