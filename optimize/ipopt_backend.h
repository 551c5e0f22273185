// The Ipopt adapter: the Nlp as an Ipopt TNLP. Exact first derivatives; the
// Hessian of the Lagrangian is approximated by limited-memory BFGS, or, by
// option, by central differences of the exact Lagrangian gradient (labelled as
// such: no exact second derivatives exist, the kernels give first derivatives
// only). Ipopt prints nothing. Ipopt's headers stay in the .cc file.
#pragma once

#include <bipedgen/optimize/nlp.h>
#include <bipedgen/optimize/solve_status.h>

namespace bipedgen::optimize {

// Ipopt's codes map as: Solve_Succeeded -> kSolved; Solved_To_Acceptable_Level
// -> kSolved if the constraints hold within settings.constraint_tolerance,
// else kStalled; Infeasible_Problem_Detected -> kInfeasible;
// Maximum_Iterations/CpuTime_Exceeded -> kIterationLimit; the rest -> kFailed.
SolveReport SolveWithIpopt(Nlp& nlp, const IpoptSettings& settings);

}  // namespace bipedgen::optimize
