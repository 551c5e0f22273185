// The ZMP and the feet along the gait with their exact derivatives with
// respect to the sway parameters, from the generated sensitivity kernels
// (no finite differences): what the sway optimizer's constraints need.
#pragma once

#include <Eigen/Core>

#include <array>
#include <vector>

#include <bipedgen/runtime/analysis.h>

namespace bipedgen::runtime {

// Per sample: the quantities the constraints are built from.
struct SwaySample {
  Vec2 zmp;                 // the chosen ZMP form, in R
  std::array<Vec2, 2> sole;  // S_L, S_R in R
  double th2 = 0, th2d = 0;  // sway angle and speed (th6 = -th2)
  // The support polygon's feet: left and/or right.
  bool left = false, right = false;
  // Derivatives along the parameters this sample depends on (at most 3:
  // two neighbouring amplitudes and the phase); others are zero.
  int n_nonzero = 0;
  std::array<int, 3> param{};
  std::array<Vec2, 3> d_zmp{};
  std::array<std::array<Vec2, 2>, 3> d_sole{};
  std::array<double, 3> d_th2{}, d_th2d{}, d_th2dd{};
};

// A sample's ZMP (the chosen form) and soles, rows zmp x, y, S_L x, y, S_R
// x, y, differentiated with respect to the state: columns q, then qd, then
// qdd (q order each). For a balance that moves every joint.
using StateGradient = Eigen::Matrix<double, 6, 3 * kJointCount>;

struct SensitivityWorkspace {
  std::vector<SwaySample> samples;
  std::vector<StateGradient> state_gradient;  // filled when with_state_gradient
  // With the state gradient, per sample: the state the kernels were given,
  // q, qd, then qdd (the sway added), so a caller need not evaluate the joints again.
  std::vector<std::array<double, 3 * kJointCount>> state;
  // The batch kernels' arguments and outputs (structure of arrays), the
  // left-support samples first, then the right-support ones; column[i] is
  // sample i's place in its group (set by each call).
  std::vector<double> batch_in, batch_out;
  std::vector<int> column;
  explicit SensitivityWorkspace(const GaitPlan& plan, bool with_state_gradient = false);
};

// Parameters are ordered amplitudes 0 .. n-1, then the phase (index n).
// No allocation.
void AnalyzeSensitivity(const GaitPlan& plan, const SwayParameters& sway, ZmpForm form,
                        SensitivityWorkspace& ws) noexcept;

}  // namespace bipedgen::runtime
