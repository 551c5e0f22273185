#include <bipedgen/optimize/nlp.h>

#include <algorithm>
#include <cmath>

namespace bipedgen::optimize {

std::string Nlp::VariableName(int i) const {
  std::string name = "x";  // not "x" + to_string(i): GCC 12 warns falsely there (-Wrestrict, PR 105329)
  name += std::to_string(i);
  return name;
}

void Nlp::ConstraintsOfRows(std::span<const double> x, std::span<const int> rows, std::span<double> g) {
  std::vector<double> all(num_constraints());
  Constraints(x, all);
  for (std::size_t i = 0; i < rows.size(); ++i) g[i] = all[rows[i]];
}

void Nlp::JacobianValuesOfRows(std::span<const double> x, std::span<const int> rows, std::span<double> values) {
  const SparsityPattern& p = JacobianStructure();
  std::vector<double> all(p.size());
  JacobianValues(x, all);
  std::vector<char> in(num_constraints(), 0);
  for (const int r : rows) in[r] = 1;
  std::size_t k = 0;
  for (int e = 0; e < p.size(); ++e)
    if (in[p.rows[e]]) values[k++] = all[e];
}

double MaxViolation(Nlp& nlp, std::span<const double> x) {
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  std::vector<double> lo(n), hi(n), g(m), glo(m), ghi(m);
  nlp.VariableBounds(lo, hi);
  double worst = 0.0;
  for (int i = 0; i < n; ++i) worst = std::max({worst, lo[i] - x[i], x[i] - hi[i]});
  nlp.Constraints(x, g);
  nlp.ConstraintBounds(glo, ghi);
  for (int i = 0; i < m; ++i) {
    if (!std::isfinite(g[i])) return kInfinity;  // a NaN must not pass as feasible
    worst = std::max({worst, glo[i] - g[i], g[i] - ghi[i]});
  }
  return worst;
}

}  // namespace bipedgen::optimize
