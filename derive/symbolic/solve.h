// Symbolic solution of a square linear system A(x) u = b(x) by Gaussian
// elimination with zero-tested pivots.
//
// The equations are expressions eq_i == 0, affine in the unknowns. A and b are
// read off symbolically: A_ij = d eq_i / d u_j (with the unknowns set to 0),
// b_i = -eq_i(u = 0). Affinity is checked: every d A_ij / d u_k must be zero
// (structurally, else by TestZero), otherwise std::invalid_argument.
//
// Pivoting: at step k the pivot is the first row r >= k (in the current row
// order, so deterministic) whose entry in column k is not identically zero
// under options.assumptions (TestZero). Entries found identically zero are
// treated as exactly zero from then on, so the solution is valid where the
// assumptions hold. No pivot -> std::invalid_argument ("singular").
//
// Denominators: for each pivot p, 1/p is a product of negative powers of bases
// b (1/(2 x (a+b)) = (1/2) x^-1 (a+b)^-1); every such base is reported once,
// in pivot order, with origin "pivot k (unknown <name>)". These are exactly
// the divisions the elimination introduces; divisions already present in the
// equations are not listed. The assumptions are used only for zero tests: the
// returned values are not substituted.
#pragma once

#include <span>
#include <string>
#include <vector>

#include <bipedgen/derive/symbolic/expr.h>
#include <bipedgen/derive/symbolic/zero_test.h>

namespace bipedgen::symbolic {

struct Denominator {
  Expr expr;
  std::string origin;  // e.g. "pivot 2 (unknown u3)"
};

struct LinearSolution {
  std::vector<Expr> values;                // one per unknown, in the unknowns' order
  std::vector<Denominator> denominators;   // every denominator introduced, deduplicated, in order
  std::vector<int> pivot_order;            // pivot_order[k]: the equation used as pivot row at step k
};

// Preconditions: equations.size() == unknowns.size(); unknowns are distinct
// symbols. Throws std::invalid_argument otherwise, for a non-affine equation,
// or for a singular system.
LinearSolution SolveLinear(std::span<const Expr> equations, std::span<const Expr> unknowns,
                           const ZeroTestOptions& assumptions = {});

}  // namespace bipedgen::symbolic
