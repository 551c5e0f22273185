// The bipedgen command's exit codes (docs/errors.md).
#pragma once

namespace bipedgen::app {

enum class ExitCode : int {
  kOk = 0,
  kInternalError = 1,  // a bug: an unexpected exception
  kBadInput = 2,       // usage error, unreadable or invalid robot, gait or option
  kInfeasible = 3,     // the problem has no solution (for example no sway keeps the ZMP in the foot)
  kStale = 4,          // derive --check: generated/ differs from the derivation
  kNotConverged = 5,   // the solver stopped without an answer: iteration limit, stall or failure
  kFalls = 6,          // simulate: the walk falls in the physics engine
};

constexpr int ToInt(ExitCode c) noexcept { return static_cast<int>(c); }

}  // namespace bipedgen::app
