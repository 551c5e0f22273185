// Numeric evaluation of expressions, memoised over the DAG (each node once).
// Integer powers use repeated squaring; select evaluates both branches (like
// the emitted code) and picks one; less gives 1 or 0.
// Errors: a symbol missing from the environment throws std::invalid_argument
// naming it. Non-finite results are returned, not thrown.
#pragma once

#include <span>
#include <unordered_map>
#include <vector>

#include <bipedgen/derive/symbolic/expr.h>

namespace bipedgen::symbolic {

// symbol -> value.
template <typename T>
using Environment = std::unordered_map<Expr, T>;

double Evaluate(Expr f, const Environment<double>& env);
long double EvaluateLong(Expr f, const Environment<long double>& env);
// One shared memo across the outputs.
std::vector<double> Evaluate(std::span<const Expr> fs, const Environment<double>& env);
std::vector<long double> EvaluateLong(std::span<const Expr> fs, const Environment<long double>& env);

// The symbols the expressions depend on, sorted by name (deterministic).
std::vector<Expr> FreeSymbols(std::span<const Expr> fs);
std::vector<Expr> FreeSymbols(Expr f);

// Height of the DAG: 0 for leaves, 1 + max over children otherwise.
int Depth(Expr f);
// Number of distinct nodes reachable from the roots.
std::size_t DagSize(std::span<const Expr> fs);

}  // namespace bipedgen::symbolic
