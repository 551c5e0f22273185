// The expression engine's canonical forms and every local rule listed in
// derive/symbolic/expr.h (R1..R12), interning, and printing.
#include <bipedgen/derive/symbolic/expr.h>

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <unordered_set>

#include <bipedgen/derive/symbolic/evaluate.h>
#include "random_expr.h"

namespace bipedgen::symbolic {
namespace {

const Expr x = Expr::Symbol("x");
const Expr y = Expr::Symbol("y");
const Expr z = Expr::Symbol("z");

TEST(symbolic_expr, DefaultIsZeroAndConstantsAreExactRationals) {
  EXPECT_TRUE(Expr().IsZero());
  EXPECT_TRUE(Expr(1).IsOne());
  EXPECT_EQ(Expr(2.0), Expr(2));
  EXPECT_EQ(Expr(0.5), Expr::Rational(1, 2));
  EXPECT_EQ(Expr(0.1), Expr::Rational(1, 10));  // decimal literal kept exact
  EXPECT_EQ(Expr(-0.0), Expr(0));
  EXPECT_EQ(Expr::Rational(6, -4), Expr::Rational(-3, 2));
  EXPECT_TRUE(Expr::Rational(2, 4).is_rational());
  EXPECT_EQ(Expr::Rational(2, 4).numerator(), 1);
  EXPECT_EQ(Expr::Rational(2, 4).denominator(), 2);
  EXPECT_EQ(Expr(0.1) + Expr(0.2), Expr::Rational(3, 10));
  EXPECT_TRUE((Expr(0.1) + Expr(0.2) - Expr(0.3)).IsZero());
  Expr irrational(std::sqrt(2.0));
  EXPECT_FALSE(irrational.is_rational());
  EXPECT_EQ(irrational.constant_value(), std::sqrt(2.0));
  EXPECT_THROW(Expr::Rational(1, 0), std::invalid_argument);
  EXPECT_THROW(Expr(std::nan("")), std::invalid_argument);
  EXPECT_THROW(Expr::Symbol(""), std::invalid_argument);
}

TEST(symbolic_expr, RationalOverflowFallsBackToDouble) {
  Expr big = Expr::Rational(std::int64_t{1} << 62, 3);
  Expr r = big * big;
  ASSERT_TRUE(r.is_constant());
  EXPECT_FALSE(r.is_rational());
  EXPECT_DOUBLE_EQ(r.constant_value(), std::ldexp(1.0, 124) / 9.0);
}

TEST(symbolic_expr, InterningGivesSameNodeForSameStructure) {
  Expr a = sin(x) * y + cos(z);
  Expr b = sin(x) * y + cos(z);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a.id(), b.id());
  EXPECT_EQ(Expr::Symbol("x"), x);
  EXPECT_EQ(Expr::Symbol("x").id(), x.id());
  EXPECT_EQ(Expr::FromId(a.id()), a);
  Expr before = Expr::Symbol("interning_fresh_symbol");
  Expr after = Expr::Symbol("interning_fresh_symbol2");
  EXPECT_LT(before.id(), after.id());  // ids in creation order
  EXPECT_EQ(std::hash<Expr>{}(a), std::hash<Expr>{}(b));
}

TEST(symbolic_expr, CanonicalOrderOfSumsAndProducts) {
  EXPECT_EQ(x + y, y + x);
  EXPECT_EQ(x * y, y * x);
  EXPECT_EQ((x + y) + z, x + (y + z));
  EXPECT_EQ((x * y) * z, z * (y * x));
  Expr s = z + y + x + 3;
  ASSERT_EQ(s.kind(), Kind::kAdd);
  ASSERT_EQ(s.args().size(), 4u);
  EXPECT_EQ(s.args()[0], Expr(3));  // constant first, then by id
  EXPECT_TRUE(ExprIdLess{}(s.args()[1], s.args()[2]));
  EXPECT_TRUE(ExprIdLess{}(s.args()[2], s.args()[3]));
  Expr p = 2 * z * y * x;
  ASSERT_EQ(p.kind(), Kind::kMul);
  EXPECT_EQ(p.args()[0], Expr(2));
  EXPECT_TRUE(ExprIdLess{}(p.args()[1], p.args()[2]));
}

TEST(symbolic_expr, R1ConstantFolding) {
  EXPECT_EQ(Expr(2) + Expr(3), Expr(5));
  EXPECT_EQ(Expr(2) * Expr::Rational(1, 3), Expr::Rational(2, 3));
  EXPECT_EQ(Expr(1) / Expr(3), Expr::Rational(1, 3));
  EXPECT_EQ(Expr(7) - Expr(7), Expr(0));
  EXPECT_EQ(pow(Expr::Rational(2, 3), 3), Expr::Rational(8, 27));
  EXPECT_EQ(pow(Expr(2), -2), Expr::Rational(1, 4));
  EXPECT_EQ(abs(Expr(-3)), Expr(3));
  EXPECT_EQ(sin(Expr(1)), Expr(std::sin(1.0)));
  EXPECT_EQ(cos(Expr(2)), Expr(std::cos(2.0)));
  EXPECT_EQ(less(Expr(1), Expr(2)), Expr(1));
  EXPECT_EQ(less(Expr(2), Expr(1)), Expr(0));
  EXPECT_EQ(sqrt(Expr::Rational(9, 4)), Expr::Rational(3, 2));
  EXPECT_EQ(sqrt(Expr(2)).kind(), Kind::kSqrt);  // not exact: stays symbolic
  EXPECT_EQ(sqrt(Expr(6.25)), Expr(2.5));
  EXPECT_EQ(2 * x * 3, 6 * x);
  EXPECT_EQ(pow(Expr(-1), 1000000001), Expr(-1));  // no long loops for 0, 1, -1
  EXPECT_EQ(pow(Expr(1), 2000000000), Expr(1));
  EXPECT_EQ(pow(Expr(0), 7), Expr(0));
  EXPECT_THROW(x / Expr(0), std::invalid_argument);
  EXPECT_THROW(pow(Expr(0), -1), std::invalid_argument);
}

TEST(symbolic_expr, R2AddZero) {
  EXPECT_EQ(x + 0, x);
  EXPECT_EQ(0 + x, x);
  EXPECT_EQ(x + y - y, x);
}

TEST(symbolic_expr, R3MulOne) {
  EXPECT_EQ(x * 1, x);
  EXPECT_EQ(1 * x, x);
  EXPECT_EQ(x * 2 * 0.5, x);
}

TEST(symbolic_expr, R4MulZero) {
  EXPECT_EQ(x * 0, Expr(0));
  EXPECT_EQ(0 * (x + y), Expr(0));
  EXPECT_EQ(sin(x) * y * 0.0, Expr(0));
}

TEST(symbolic_expr, R5SubtractSelfAndLikeTerms) {
  EXPECT_EQ(x - x, Expr(0));
  EXPECT_EQ(sin(x) * y - y * sin(x), Expr(0));
  EXPECT_EQ(2 * x + 3 * x, 5 * x);
  EXPECT_EQ(x + x, 2 * x);
  EXPECT_EQ(2 * x * y + 3 * y * x, 5 * x * y);
  EXPECT_EQ(x + y - x, y);
  EXPECT_EQ((x + y) + (z - x), y + z);
  EXPECT_EQ(0.5 * x + 0.5 * x, x);
  // Like terms are collected among direct terms only: (x+y) as a factor is not expanded.
  Expr s = 2 * (x + y) - 2 * x - 2 * y;
  EXPECT_NE(s, Expr(0));
}

TEST(symbolic_expr, R6DoubleNegation) {
  EXPECT_EQ(-(-x), x);
  EXPECT_EQ(-(-(x + y)), x + y);
  EXPECT_EQ(-(-(2 * x)), 2 * x);
  Expr neg = -x;
  ASSERT_EQ(neg.kind(), Kind::kMul);
  EXPECT_EQ(neg.args()[0], Expr(-1));
}

TEST(symbolic_expr, R7PowersCombine) {
  EXPECT_EQ(x * x, pow(x, 2));
  EXPECT_EQ(x * x * x, pow(x, 3));
  EXPECT_EQ(pow(x, 2) * pow(x, 3), pow(x, 5));
  EXPECT_EQ(x / x, Expr(1));
  EXPECT_EQ(pow(x, 3) / x, pow(x, 2));
  EXPECT_EQ(x * y / x, y);
  EXPECT_EQ(square(x), pow(x, 2));
  Expr d = x / y;
  ASSERT_EQ(d.kind(), Kind::kMul);
  EXPECT_EQ(d.args()[1].kind() == Kind::kPow ? d.args()[1] : d.args()[0], pow(y, -1));
}

TEST(symbolic_expr, R8PowRules) {
  EXPECT_EQ(pow(x, 0), Expr(1));
  EXPECT_EQ(pow(Expr(0), 0), Expr(1));
  EXPECT_EQ(pow(x, 1), x);
  EXPECT_EQ(pow(pow(x, 2), 3), pow(x, 6));
  EXPECT_EQ(pow(x * y, 2), pow(x, 2) * pow(y, 2));
  EXPECT_EQ(pow(2 * x, -1), Expr::Rational(1, 2) * pow(x, -1));
  EXPECT_EQ(pow(sqrt(x + y), 2), x + y);
  EXPECT_EQ(pow(sqrt(x), 4), pow(x, 2));
  EXPECT_EQ(sqrt(x) * sqrt(x), x);
  EXPECT_EQ(pow(sqrt(x), 3).kind(), Kind::kPow);
  Expr p = pow(x + y, 2);
  ASSERT_EQ(p.kind(), Kind::kPow);
  EXPECT_EQ(p.exponent(), 2);
  EXPECT_EQ(p.args()[0], x + y);
}

TEST(symbolic_expr, R9TrigRules) {
  EXPECT_EQ(sin(Expr(0)), Expr(0));
  EXPECT_EQ(cos(Expr(0)), Expr(1));
  EXPECT_EQ(sin(-x), -sin(x));
  EXPECT_EQ(cos(-x), cos(x));
  EXPECT_EQ(sin(-2 * x), -sin(2 * x));
  EXPECT_EQ(cos(-2 * x * y), cos(2 * x * y));
  EXPECT_EQ(sin(x) + sin(-x), Expr(0));
}

TEST(symbolic_expr, R10AbsRules) {
  EXPECT_EQ(abs(abs(x)), abs(x));
  EXPECT_EQ(abs(-x), abs(x));
  EXPECT_EQ(abs(-3 * x), 3 * abs(x));
  EXPECT_EQ(abs(2 * x * y), 2 * abs(x * y));
}

TEST(symbolic_expr, R11LessAndSelect) {
  EXPECT_EQ(less(x, x), Expr(0));
  EXPECT_EQ(select(Expr(1), x, y), x);
  EXPECT_EQ(select(Expr(0), x, y), y);
  EXPECT_EQ(select(Expr(-2.5), x, y), x);
  EXPECT_EQ(select(less(x, y), z, z), z);
  EXPECT_EQ(select(less(Expr(3), Expr(1)), x, y), y);
  Expr s = select(less(x, y), x, y);
  ASSERT_EQ(s.kind(), Kind::kSelect);
  EXPECT_EQ(s.args()[0], less(x, y));
}

TEST(symbolic_expr, R12Flattening) {
  Expr s = (x + y) + (z + 1);
  ASSERT_EQ(s.kind(), Kind::kAdd);
  EXPECT_EQ(s.args().size(), 4u);
  Expr p = (x * y) * (z * 2);
  ASSERT_EQ(p.kind(), Kind::kMul);
  EXPECT_EQ(p.args().size(), 4u);
  for (const Expr& a : s.args()) EXPECT_NE(a.kind(), Kind::kAdd);
  for (const Expr& a : p.args()) EXPECT_NE(a.kind(), Kind::kMul);
}

TEST(symbolic_expr, SplitCoefficient) {
  auto [c, rest] = SplitCoeff(-3 * x * y);
  EXPECT_EQ(c, Expr(-3));
  EXPECT_EQ(rest, x * y);
  auto [c1, rest1] = SplitCoeff(sin(x));
  EXPECT_EQ(c1, Expr(1));
  EXPECT_EQ(rest1, sin(x));
}

TEST(symbolic_expr, ToStringIsReadableAndOrderIndependent) {
  EXPECT_EQ((x + 2 * y - 1).ToString(), "2*y + x - 1");
  EXPECT_EQ((x / (y * z)).ToString(), "x/(y*z)");
  EXPECT_EQ((-x).ToString(), "-x");
  EXPECT_EQ((x - y).ToString(), "x - y");
  EXPECT_EQ(pow(x + y, 2).ToString(), "(x + y)^2");
  EXPECT_EQ((Expr::Rational(3, 4) * x).ToString(), "3*x/4");
  EXPECT_EQ(sin(x).ToString(), "sin(x)");
  EXPECT_EQ(select(less(x, Expr(0)), Expr(-1), Expr(1)).ToString(), "select((x < 0), -1, 1)");
  EXPECT_EQ(Expr(std::sqrt(2.0)).ToString(), "1.4142135623730951");
  // Same text whichever operand was created first.
  Expr p = Expr::Symbol("order_p"), q = Expr::Symbol("order_q");
  Expr q2 = Expr::Symbol("order_r2"), p2 = Expr::Symbol("order_r1");
  EXPECT_EQ((p + q).ToString(), "order_p + order_q");
  EXPECT_EQ((q2 + p2).ToString(), "order_r1 + order_r2");
}

TEST(symbolic_expr, AccessorsRejectWrongKinds) {
  EXPECT_THROW(x.constant_value(), std::logic_error);
  EXPECT_THROW(Expr(1).symbol_name(), std::logic_error);
  EXPECT_THROW(x.exponent(), std::logic_error);
  EXPECT_EQ(x.symbol_name(), "x");
  EXPECT_EQ(KindName(Kind::kSelect), "Select");
}

// Random expressions against the same operations done directly in double.
TEST(symbolic_values, RandomExpressionsMatchDirectEvaluation) {
  testing::RandomExprGenerator gen(7);
  const auto& s = gen.symbols();
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    auto r = gen.Make(4);
    for (int k = 0; k < 5; ++k) {
      auto p = gen.Point();
      Environment<double> env{{s[0], p[0]}, {s[1], p[1]}, {s[2], p[2]}, {s[3], p[3]}};
      double expected = r.eval(p);
      double got = Evaluate(r.expr, env);
      ASSERT_TRUE(std::isfinite(expected));
      EXPECT_NEAR(got, expected, 1e-9 * (1 + std::abs(expected))) << r.expr.ToString();
      ++checked;
    }
  }
  EXPECT_EQ(checked, 1500);
}

TEST(symbolic_values, EvaluateSharedMemoAndErrors) {
  Expr f = sin(x) * y;
  std::vector<Expr> fs = {f, f + 1, x};
  Environment<double> env{{x, 0.5}, {y, 2.0}};
  auto v = Evaluate(fs, env);
  EXPECT_DOUBLE_EQ(v[0], std::sin(0.5) * 2.0);
  EXPECT_DOUBLE_EQ(v[1], std::sin(0.5) * 2.0 + 1);
  EXPECT_DOUBLE_EQ(v[2], 0.5);
  EXPECT_THROW(Evaluate(f + z, env), std::invalid_argument);
  Environment<long double> envl{{x, 0.5L}, {y, 2.0L}};
  EXPECT_NEAR(static_cast<double>(EvaluateLong(f, envl)), std::sin(0.5) * 2.0, 1e-15);
  auto free = FreeSymbols(std::vector<Expr>{z * y + x, y});
  ASSERT_EQ(free.size(), 3u);
  EXPECT_EQ(free[0], x);
  EXPECT_EQ(free[1], y);
  EXPECT_EQ(free[2], z);
}

}  // namespace
}  // namespace bipedgen::symbolic
