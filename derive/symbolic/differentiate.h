// Symbolic differentiation, forward mode, memoised over the DAG: every pass
// visits each node once, so the cost is linear in the DAG size and shared
// sub-expressions get shared derivatives.
//
// Rules (one per node kind):
//   c' = 0, x' = 1 for the variable and 0 for other symbols,
//   (a + b)' = a' + b',  (a*b*...)' = sum_i a_i' * prod_{j != i} a_j,
//   (x^n)' = n*x^(n-1)*x',  sin' = cos*x',  cos' = -sin*x',
//   sqrt(x)' = x' / (2*sqrt(x)),  abs(x)' = select(less(x, 0), -1, 1)*x',
//   less' = 0,  select(c, a, b)' = select(c, a', b').
// Errors: a variable that is not a symbol, duplicated variables or mismatched
// sizes throw std::invalid_argument.
#pragma once

#include <span>
#include <unordered_map>
#include <vector>

#include <bipedgen/derive/symbolic/expr.h>

namespace bipedgen::symbolic {

// Partial derivative of f with respect to the symbol `symbol`.
Expr Differentiate(Expr f, Expr symbol);
// Partial derivatives of several outputs with respect to one symbol, sharing
// one memo (one pass over the union of their DAGs).
std::vector<Expr> Differentiate(std::span<const Expr> fs, Expr symbol);

// [df/dvars_0, df/dvars_1, ...].
std::vector<Expr> Gradient(Expr f, std::span<const Expr> vars);

// J[i][j] = d fs_i / d vars_j (rows = fs); one pass per variable over all fs.
std::vector<std::vector<Expr>> Jacobian(std::span<const Expr> fs, std::span<const Expr> vars);

// sum_i df/dvars_i * v_i in one forward pass, without forming the gradient.
// Precondition: vars.size() == v.size(), vars are distinct symbols.
Expr DirectionalDerivative(Expr f, std::span<const Expr> vars, std::span<const Expr> v);
// The same for several outputs with one shared memo.
std::vector<Expr> DirectionalDerivative(std::span<const Expr> fs, std::span<const Expr> vars,
                                        std::span<const Expr> v);

// symbol -> its time derivative (q -> qd, qd -> qdd); absent symbols are
// constant in time. Keys must be symbols.
using RateMap = std::unordered_map<Expr, Expr>;

// d/dt f by the chain rule through the rates (a directional derivative along
// the rates).
Expr TimeDerivative(Expr f, const RateMap& rates);
// One shared memo: the time derivatives of a vector of positions share their
// sub-expressions.
std::vector<Expr> TimeDerivative(std::span<const Expr> fs, const RateMap& rates);

}  // namespace bipedgen::symbolic
