// What the printer shares with the pool (expr.cc): a constant node's value,
// the shape of a term, the hash mix. Internal to derive/symbolic.
#pragma once

#include <cstdint>

#include <bipedgen/derive/symbolic/expr.h>
#include <bipedgen/derive/symbolic/number.h>

namespace bipedgen::symbolic::internal {

// splitmix64's finaliser over a running combination.
std::uint64_t Mix(std::uint64_t h, std::uint64_t v);
// The value of a Constant node.
Number NumberOf(const detail::Node* n);
Number NumberOf(Expr e);
// A Mul whose first argument is its (constant) coefficient.
bool HasCoefficient(Expr e);
bool HasNegativeCoefficient(Expr x);

}  // namespace bipedgen::symbolic::internal
