// The NLopt adapter: gradient-based SLSQP (default) or MMA with the exact
// first derivatives, or derivative-free COBYLA. NLopt's headers stay in the
// .cc file.
#pragma once

#include <string>

#include <bipedgen/optimize/nlp.h>
#include <bipedgen/optimize/solve_status.h>

namespace bipedgen::optimize {

// Bounds on functions, l <= g <= u, become NLopt's c(x) <= 0 rows (g - u and
// l - g for each finite bound; l == u an equality row); the Jacobian is
// scattered into NLopt's dense per-row gradients.
SolveReport SolveWithNlopt(Nlp& nlp, const NloptSettings& settings);

// NLopt's code (nlopt_result) against the constraints: a success, stopval,
// ftol or xtol stop counts as kSolved only when max_violation <= tolerance,
// else kStalled (an xtol stop says the steps became small, not that the point
// is feasible). maxeval/maxtime: kIterationLimit; anything else: kFailed.
// *note says why when the status is not what the code suggests.
SolveStatus ClassifyNloptResult(int code, double max_violation, double tolerance, std::string* note);

}  // namespace bipedgen::optimize
