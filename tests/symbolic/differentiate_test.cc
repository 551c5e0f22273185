// Derivatives against central finite differences (with one Richardson step),
// forward-mode consistency, time derivatives, and substitution.
#include <bipedgen/derive/symbolic/differentiate.h>

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include <bipedgen/derive/symbolic/evaluate.h>
#include <bipedgen/derive/symbolic/substitute.h>
#include "random_expr.h"

namespace bipedgen::symbolic {
namespace {

const Expr x = Expr::Symbol("x");
const Expr y = Expr::Symbol("y");

Environment<double> Env(const std::array<Expr, 4>& s, const std::array<double, 4>& p) {
  return {{s[0], p[0]}, {s[1], p[1]}, {s[2], p[2]}, {s[3], p[3]}};
}

// d/dp_i of f at p: Richardson-extrapolated central difference, error O(h^4)
// plus rounding O(eps * |f| / h).
double FiniteDifference(Expr f, const std::array<Expr, 4>& s, std::array<double, 4> p, int i) {
  auto central = [&](double h) {
    auto plus = p, minus = p;
    plus[i] += h;
    minus[i] -= h;
    return (Evaluate(f, Env(s, plus)) - Evaluate(f, Env(s, minus))) / (2 * h);
  };
  const double h = 2e-3;
  return (4 * central(h / 2) - central(h)) / 3;
}

TEST(symbolic_derivative, RandomExpressionsFirstAndSecondDerivatives) {
  testing::RandomExprGenerator gen(11);
  const auto& s = gen.symbols();
  int checked = 0;
  for (int trial = 0; trial < 150; ++trial) {
    auto r = gen.Make(4, /*with_guards=*/false);
    for (int k = 0; k < 3; ++k) {
      auto p = gen.Point();
      int i = (trial + k) % 4;
      int j = (trial + 2 * k + 1) % 4;
      Expr d1 = Differentiate(r.expr, s[i]);
      Expr d2 = Differentiate(d1, s[j]);
      double f = std::abs(Evaluate(r.expr, Env(s, p)));
      double sym1 = Evaluate(d1, Env(s, p));
      double fd1 = FiniteDifference(r.expr, s, p, i);
      EXPECT_NEAR(sym1, fd1, 1e-7 * (1 + std::abs(sym1) + f)) << r.expr.ToString();
      double sym2 = Evaluate(d2, Env(s, p));
      double fd2 = FiniteDifference(d1, s, p, j);
      EXPECT_NEAR(sym2, fd2, 1e-7 * (1 + std::abs(sym2) + std::abs(sym1))) << r.expr.ToString();
      ++checked;
    }
  }
  EXPECT_EQ(checked, 450);
}

TEST(symbolic_derivative, RulesPerKind) {
  EXPECT_EQ(Differentiate(Expr(3), x), Expr(0));
  EXPECT_EQ(Differentiate(x, x), Expr(1));
  EXPECT_EQ(Differentiate(y, x), Expr(0));
  EXPECT_EQ(Differentiate(x * y, x), y);
  EXPECT_EQ(Differentiate(pow(x, 3), x), 3 * pow(x, 2));
  EXPECT_EQ(Differentiate(sin(x), x), cos(x));
  EXPECT_EQ(Differentiate(cos(x), x), -sin(x));
  EXPECT_EQ(Differentiate(sqrt(x), x), Expr::Rational(1, 2) / sqrt(x));
  EXPECT_EQ(Differentiate(abs(x), x), select(less(x, Expr(0)), Expr(-1), Expr(1)));
  EXPECT_EQ(Differentiate(less(x, y), x), Expr(0));
  EXPECT_EQ(Differentiate(select(less(x, y), x * x, y), x), select(less(x, y), 2 * x, Expr(0)));
  EXPECT_EQ(Differentiate(1 / x, x), -pow(x, -2));
  EXPECT_THROW(Differentiate(x, x + y), std::invalid_argument);
}

TEST(symbolic_derivative, GradientJacobianAndDirectional) {
  testing::RandomExprGenerator gen(5);
  const auto& s = gen.symbols();
  std::vector<Expr> fs;
  for (int i = 0; i < 3; ++i) fs.push_back(gen.Make(4, false).expr);
  std::vector<Expr> v = {Expr(0.5) * s[1], Expr(-2), sin(s[0]), Expr(1) + s[3]};
  auto jac = Jacobian(fs, s);
  ASSERT_EQ(jac.size(), 3u);
  ASSERT_EQ(jac[0].size(), 4u);
  auto dirs = DirectionalDerivative(fs, s, v);
  for (int k = 0; k < 5; ++k) {
    auto env = Env(s, gen.Point());
    for (std::size_t i = 0; i < fs.size(); ++i) {
      auto grad = Gradient(fs[i], s);
      double dot = 0;
      for (int j = 0; j < 4; ++j) {
        EXPECT_EQ(grad[j], jac[i][j]);
        dot += Evaluate(grad[j], env) * Evaluate(v[j], env);
      }
      double dir = Evaluate(dirs[i], env);
      EXPECT_NEAR(dir, dot, 1e-12 * (1 + std::abs(dot)));
      EXPECT_EQ(DirectionalDerivative(fs[i], s, v), dirs[i]);
    }
  }
  EXPECT_THROW(DirectionalDerivative(fs[0], s, std::span<const Expr>(v).first(2)), std::invalid_argument);
  std::vector<Expr> twice = {x, x};
  std::vector<Expr> ones = {Expr(1), Expr(1)};
  EXPECT_THROW(DirectionalDerivative(x, twice, ones), std::invalid_argument);
}

TEST(symbolic_derivative, TimeDerivativeTwiceMatchesHandFormula) {
  Expr q = Expr::Symbol("q"), qd = Expr::Symbol("qd"), qdd = Expr::Symbol("qdd");
  RateMap rates{{q, qd}, {qd, qdd}};
  Expr f = sin(q) * q * q;
  Expr f1 = TimeDerivative(f, rates);
  Expr f2 = TimeDerivative(f1, rates);
  Expr s = sin(q), c = cos(q);
  Expr hand1 = c * qd * q * q + 2 * q * qd * s;
  Expr hand2 = -s * q * q * qd * qd + c * q * q * qdd + 4 * c * q * qd * qd + 2 * s * qd * qd + 2 * s * q * qdd;
  EXPECT_EQ(f1, hand1);
  for (double t : {-1.3, 0.2, 0.9}) {
    Environment<double> env{{q, t}, {qd, 0.7 - t}, {qdd, 1.1 * t + 0.3}};
    EXPECT_NEAR(Evaluate(f2, env), Evaluate(hand2, env), 1e-13);
  }
  // A vector of positions: velocities share the rate sub-expressions.
  std::vector<Expr> positions = {sin(q), sin(q) * cos(q)};
  auto velocities = TimeDerivative(positions, rates);
  EXPECT_EQ(velocities[0], cos(q) * qd);
  EXPECT_EQ(TimeDerivative(Expr::Symbol("time_const"), rates), Expr(0));
}

TEST(symbolic_derivative, LongChainDifferentiatesLinearly) {
  // 1000 nested sin/cos products: a tree expansion would be astronomically large.
  Expr f = x;
  for (int i = 0; i < 1000; ++i) f = (i % 2 ? sin(f) : cos(f)) * (x + Expr(i % 7));
  Expr d = Differentiate(f, x);
  EXPECT_FALSE(d.IsZero());
  double v = Evaluate(d, Environment<double>{{x, 0.1}});
  EXPECT_TRUE(std::isfinite(v));
}

TEST(symbolic_substitute, ReplacesAndCanonicalises) {
  Expr z = Expr::Symbol("z");
  EXPECT_EQ(Substitute(x - y, {{x, y}}), Expr(0));
  EXPECT_EQ(Substitute(sin(x) * y, {{x, Expr(0)}}), Expr(0));
  EXPECT_EQ(Substitute(sin(x) + cos(x), {{x, Expr(0)}}), Expr(1));
  // A compound node is replaced as a whole.
  EXPECT_EQ(Substitute(sin(x + y) * z, {{x + y, z}}), sin(z) * z);
  // Replacements are not substituted again.
  EXPECT_EQ(Substitute(x + y, {{x, y}, {y, z}}), y + z);
  std::vector<Expr> fs = {x * z, x + z, z};
  auto out = Substitute(fs, {{z, Expr(2)}});
  EXPECT_EQ(out[0], 2 * x);
  EXPECT_EQ(out[1], x + 2);
  EXPECT_EQ(out[2], Expr(2));
  EXPECT_EQ(Substitute(x, {}), x);
}

}  // namespace
}  // namespace bipedgen::symbolic
