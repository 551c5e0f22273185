// Substitution of nodes by expressions, memoised over the DAG. A node found in
// the map is replaced as a whole (its children are not visited); every other
// node is rebuilt through the canonicalising constructors, so the result is in
// canonical form (e.g. substituting x -> y in x - y gives 0). Replacements are
// not substituted again.
#pragma once

#include <span>
#include <unordered_map>
#include <vector>

#include <bipedgen/derive/symbolic/expr.h>

namespace bipedgen::symbolic {

// symbol (or any node) -> replacement.
using SubstitutionMap = std::unordered_map<Expr, Expr>;

Expr Substitute(Expr f, const SubstitutionMap& map);
// One shared memo across the outputs.
std::vector<Expr> Substitute(std::span<const Expr> fs, const SubstitutionMap& map);

// A node of the same kind (and exponent) as e with new children, built through
// the canonicalising constructors. Precondition: args.size() == e.args().size().
Expr Rebuild(Expr e, std::span<const Expr> args);

}  // namespace bipedgen::symbolic
