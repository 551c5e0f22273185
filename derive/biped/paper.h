// The paper against the derivation: each printed equation (2a-c, 5, 6, 16-20)
// beside the derived one, checked numerically (term by term where the print
// has terms), each disagreement named. Computed (paper.cc) apart from the
// text of docs/derivation.md it renders to (paper_document.cc).
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <bipedgen/derive/biped/derivation.h>

namespace bipedgen::biped {

// Samples of a walk, for the distance between ZMP (6) and (5) along it.
struct WalkSamples {
  std::string description;  // e.g. "default gait, optimized sway"
  std::vector<std::array<double, kQ>> q, qd, qdd;
  std::vector<int> support;  // 0: left stands (s1 = L), 1: right
};

// One printed equation (or term) against the derivation.
struct PaperRow {
  std::string equation;  // "(2b) l5 term"
  bool agrees = false;
  double max_abs_difference = 0.0;
  std::string note;
};

// Everything the comparison finds, before any text: the rows, the (5)-(6)
// distance along the walk, and the derivation's double support as the
// document shows it (expressions already printed, so no graph is needed).
struct PaperFindings {
  std::string urdf_file;  // the robot's file name, "trojnacki2011.urdf"
  std::string robot_name;
  int random_states = 0;   // how many states the numeric rows were checked at
  double agreement = 0.0;  // [m] the largest difference a numeric row agrees with
  std::vector<PaperRow> rows;

  struct WalkDistance {  // [m] ZMP (6) minus ZMP (5) along the walk
    std::string description;
    std::size_t samples = 0;
    double max = 0.0, max_x = 0.0, max_y = 0.0, rms = 0.0;
  };
  std::optional<WalkDistance> walk;  // none for an empty walk

  struct Pivot {  // of the simultaneous double-support solution
    std::string origin;
    std::string denominator;
    bool vanishes_on_flat_ground = false;
  };
  std::vector<Pivot> pivots;
  bool singular = false;  // a pivot vanishes on flat ground, proportional to the determinant
  double singular_ratio = 0.0;
  bool singular_proportional = false;

  // The staged form (16)-(22), printed.
  std::array<std::string, 2> RZ, x_moment, y_moment;
  std::string mu;
  std::vector<EquationCheck> checks;
};

struct PaperComparison {
  using Row = PaperRow;
  std::vector<Row> rows;
  std::string markdown;  // the whole of docs/derivation.md
};

// walk may be empty (then the (5)-(6) distance along a gait is left out).
PaperFindings ComputePaperFindings(const BipedDerivation& d, const model::RobotModel& robot, const WalkSamples& walk);
// docs/derivation.md.
std::string RenderPaperFindings(const PaperFindings& findings);
// Both: the rows and the document.
PaperComparison ComparePaper(const BipedDerivation& d, const model::RobotModel& robot, const WalkSamples& walk);

}  // namespace bipedgen::biped
