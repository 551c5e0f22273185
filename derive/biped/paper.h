// The paper against the derivation: each printed equation (2a-c, 5, 6, 16-20)
// beside the derived one, checked numerically (term by term where the print
// has terms), each disagreement named. Renders docs/derivation.md.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "derive/biped/derivation.h"

namespace bipedgen::biped {

// Samples of a walk, for the distance between ZMP (6) and (5) along it.
struct WalkSamples {
  std::string description;  // e.g. "default gait, optimized sway"
  std::vector<std::array<double, kQ>> q, qd, qdd;
  std::vector<int> support;  // 0: left stands (s1 = L), 1: right
};

struct PaperComparison {
  struct Row {
    std::string equation;  // "(2b) l5 term"
    bool agrees = false;
    double max_abs_difference = 0.0;
    std::string note;
  };
  std::vector<Row> rows;
  std::string markdown;  // the whole of docs/derivation.md
};

// walk may be empty (then the (5)-(6) distance along a gait is left out).
PaperComparison ComparePaper(const BipedDerivation& d, const model::RobotModel& robot, const WalkSamples& walk);

}  // namespace bipedgen::biped
