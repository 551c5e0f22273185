#include <bipedgen/derive/symbolic/solve.h>

#include <stdexcept>
#include <unordered_set>

#include <fmt/format.h>

#include <bipedgen/derive/symbolic/differentiate.h>
#include <bipedgen/derive/symbolic/substitute.h>

namespace bipedgen::symbolic {
namespace {

bool IsZero(Expr e, const ZeroTestOptions& options) {
  if (e.IsZero()) return true;
  if (e.is_constant()) return false;
  return TestZero(e, options).identically_zero;
}

// Bases of the negative powers of 1/p.
std::vector<Expr> InverseBases(Expr inverse) {
  std::vector<Expr> bases;
  auto add = [&](Expr f) {
    if (f.kind() == Kind::kPow && f.exponent() < 0) bases.push_back(f.args()[0]);
  };
  if (inverse.kind() == Kind::kMul) {
    for (const Expr& f : inverse.args()) add(f);
  } else {
    add(inverse);
  }
  return bases;
}

}  // namespace

LinearSolution SolveLinear(std::span<const Expr> equations, std::span<const Expr> unknowns,
                           const ZeroTestOptions& assumptions) {
  const std::size_t n = unknowns.size();
  if (equations.size() != n) {
    throw std::invalid_argument(fmt::format(
        "SolveLinear: expected as many equations as unknowns ({}), got {} (hint: the system must be square)", n,
        equations.size()));
  }
  SubstitutionMap at_zero;
  for (std::size_t j = 0; j < n; ++j) {
    if (!unknowns[j].is_symbol()) {
      throw std::invalid_argument(
          fmt::format("SolveLinear: unknown {} is not a symbol: {}", j, unknowns[j].ToString()));
    }
    if (!at_zero.emplace(unknowns[j], Expr(0)).second) {
      throw std::invalid_argument(
          fmt::format("SolveLinear: unknown '{}' appears twice", unknowns[j].symbol_name()));
    }
  }

  // A and b, with the affinity check.
  std::vector<std::vector<Expr>> a(n, std::vector<Expr>(n));
  std::vector<Expr> b = Substitute(equations, at_zero);
  for (Expr& bi : b) bi = -bi;
  for (std::size_t j = 0; j < n; ++j) {
    std::vector<Expr> column = Differentiate(equations, unknowns[j]);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t k = 0; k < n; ++k) {
        Expr second = Differentiate(column[i], unknowns[k]);
        if (!IsZero(second, ZeroTestOptions{{}, assumptions.ranges, assumptions.samples, assumptions.seed})) {
          throw std::invalid_argument(fmt::format(
              "SolveLinear: equation {} is not affine in the unknowns: d^2/d{} d{} = {} (hint: only linear "
              "systems A(x) u = b(x) are solved)",
              i, unknowns[j].symbol_name(), unknowns[k].symbol_name(), second.ToString()));
        }
      }
    }
    std::vector<Expr> fixed = Substitute(column, at_zero);
    for (std::size_t i = 0; i < n; ++i) a[i][j] = fixed[i];
  }

  LinearSolution solution;
  std::vector<int> row_of(n);
  for (std::size_t i = 0; i < n; ++i) row_of[i] = static_cast<int>(i);
  std::vector<Expr> inverse(n);
  std::unordered_set<Expr> seen;
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t pivot = n;
    for (std::size_t r = k; r < n; ++r) {
      if (IsZero(a[r][k], assumptions)) {
        a[r][k] = Expr(0);
      } else if (pivot == n) {
        pivot = r;
      }
    }
    if (pivot == n) {
      throw std::invalid_argument(fmt::format(
          "SolveLinear: singular system: no entry in column {} (unknown '{}') is non-zero among the remaining {} "
          "equations under the assumptions (hint: check the equations or drop a dependent one)",
          k, unknowns[k].symbol_name(), n - k));
    }
    std::swap(a[k], a[pivot]);
    std::swap(b[k], b[pivot]);
    std::swap(row_of[k], row_of[pivot]);
    solution.pivot_order.push_back(row_of[k]);
    inverse[k] = pow(a[k][k], -1);
    for (const Expr& base : InverseBases(inverse[k])) {
      if (seen.insert(base).second) {
        solution.denominators.push_back(
            {base, fmt::format("pivot {} (unknown {})", k, unknowns[k].symbol_name())});
      }
    }
    for (std::size_t r = k + 1; r < n; ++r) {
      if (a[r][k].IsZero()) continue;
      Expr factor = a[r][k] * inverse[k];
      a[r][k] = Expr(0);
      for (std::size_t j = k + 1; j < n; ++j) {
        if (!a[k][j].IsZero()) a[r][j] = a[r][j] - factor * a[k][j];
      }
      b[r] = b[r] - factor * b[k];
    }
  }
  // Back substitution.
  solution.values.assign(n, Expr(0));
  for (std::size_t k = n; k-- > 0;) {
    std::vector<Expr> terms = {b[k]};
    for (std::size_t j = k + 1; j < n; ++j) {
      if (!a[k][j].IsZero()) terms.push_back(-(a[k][j] * solution.values[j]));
    }
    solution.values[k] = Sum(terms) * inverse[k];
  }
  return solution;
}

}  // namespace bipedgen::symbolic
