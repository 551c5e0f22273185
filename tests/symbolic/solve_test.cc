// The zero test (true zeros against 1e-9 near misses, assumptions, ranges) and
// the linear solver (zero-tested pivoting, reported denominators, errors).
#include <bipedgen/derive/symbolic/solve.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <unordered_set>

#include <bipedgen/derive/symbolic/evaluate.h>
#include <bipedgen/derive/symbolic/traversal.h>
#include <bipedgen/derive/symbolic/zero_test.h>

namespace bipedgen::symbolic {
namespace {

const Expr a = Expr::Symbol("za");
const Expr b = Expr::Symbol("zb");
const Expr x = Expr::Symbol("zx");
const Expr y = Expr::Symbol("zy");

TEST(symbolic_zero_test, TrueZerosAreZero) {
  std::vector<Expr> zeros = {
      square(sin(x)) + square(cos(x)) - 1,
      pow(a + b, 2) - square(a) - 2 * a * b - square(b),
      (a + b) * (a - b) - (square(a) - square(b)),
      pow(x + Expr::Rational(1, 3), 2) - square(x) - Expr::Rational(2, 3) * x - Expr::Rational(1, 9),
      sin(a + b) - (sin(a) * cos(b) + cos(a) * sin(b)),
      (1 / (1 + square(x))) * (1 + square(x)) * a - a,
      sqrt(square(a) + 1) * sqrt(square(a) + 1) * b - (square(a) + 1) * b,
  };
  // Twenty Pythagorean identities in one sum: the bound grows with the terms.
  Expr many = Expr(-20);
  for (int i = 0; i < 20; ++i) {
    std::string name = "zt";
    name += std::to_string(i);
    Expr t = Expr::Symbol(name);
    many += square(sin(t * x)) + square(cos(t * x));
  }
  zeros.push_back(many);
  for (const Expr& z : zeros) {
    auto r = TestZero(z);
    EXPECT_TRUE(r.identically_zero) << z.ToString() << ": " << r.reason;
    if (!z.is_constant()) {
      EXPECT_GT(r.samples_used, 0);  // some simplify structurally
    }
  }
  EXPECT_TRUE(TestZero(x - x).identically_zero);  // structural
}

TEST(symbolic_zero_test, NearMissesAreNotZero) {
  std::vector<Expr> misses = {
      square(sin(x)) + square(cos(x)) - 1 + 1e-9 * x,
      pow(a + b, 2) - square(a) - 2 * a * b - square(b) + 1e-9 * a,
      sin(a + b) - (sin(a) * cos(b) + cos(a) * sin(b)) + 1e-9 * b * a,
      Expr(1e-12),
  };
  for (const Expr& m : misses) {
    auto r = TestZero(m);
    EXPECT_FALSE(r.identically_zero) << m.ToString() << ": " << r.reason;
  }
  auto r = TestZero(square(sin(x)) + square(cos(x)) - 1 + 1e-9 * x);
  EXPECT_NE(r.reason.find("not zero"), std::string::npos);
  EXPECT_GT(r.max_abs, 1e-13L);
}

TEST(symbolic_zero_test, AssumptionsAndRanges) {
  ZeroTestOptions with;
  with.assumptions = {{x, y}};
  EXPECT_FALSE(TestZero(x - y).identically_zero);
  EXPECT_TRUE(TestZero(x - y, with).identically_zero);
  EXPECT_TRUE(TestZero(square(sin(x)) + square(cos(y)) - 1, with).identically_zero);
  EXPECT_FALSE(TestZero(square(sin(x)) + square(cos(y)) - 1).identically_zero);
  ZeroTestOptions positive;
  positive.ranges = {{x, {0.5, 2.0}}};
  EXPECT_TRUE(TestZero(abs(x) - x, positive).identically_zero);
  EXPECT_FALSE(TestZero(abs(x) - x).identically_zero);
  ZeroTestOptions bad;
  bad.ranges = {{x, {2.0, 1.0}}};
  EXPECT_THROW(TestZero(x, bad), std::invalid_argument);
  // Points where the expression is not finite are redrawn.
  ZeroTestOptions straddle;
  straddle.ranges = {{x, {-1.0, 1.0}}};
  auto r = TestZero(sqrt(x) * sqrt(x + 2) - sqrt(x) * sqrt(x + 2), straddle);
  EXPECT_TRUE(r.identically_zero);
  auto s = TestZero(sqrt(x) * sqrt(x + 2) - sqrt(square(x) + 2 * x), straddle);
  EXPECT_TRUE(s.identically_zero) << s.reason;
  EXPECT_EQ(s.samples_used, 32);
}

// Bases of every negative power in the DAG of the values.
std::unordered_set<Expr> DivisionBases(const std::vector<Expr>& values) {
  std::unordered_set<Expr> bases;
  PostOrder(values, [&](Expr e) {
    if (e.kind() == Kind::kPow && e.exponent() < 0) bases.insert(e.args()[0]);
  });
  return bases;
}

TEST(symbolic_solve, ZeroTestedPivotAndExactDenominators) {
  Expr u1 = Expr::Symbol("su1"), u2 = Expr::Symbol("su2"), u3 = Expr::Symbol("su3");
  Expr t = Expr::Symbol("st");
  // a11 is identically zero but not structurally: the naive pivot must be skipped.
  Expr a11 = square(sin(t)) + square(cos(t)) - 1;
  std::vector<std::vector<Expr>> A = {{a11, x, Expr(2)}, {y + 1, Expr(3), x * y}, {cos(t), x - y, Expr(5)}};
  std::vector<Expr> rhs = {sin(t), x, Expr(1)};
  std::vector<Expr> u = {u1, u2, u3};
  std::vector<Expr> eqs;
  for (int i = 0; i < 3; ++i) {
    Expr e = -rhs[static_cast<std::size_t>(i)];
    for (int j = 0; j < 3; ++j) e += A[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] * u[static_cast<std::size_t>(j)];
    eqs.push_back(e);
  }
  LinearSolution sol = SolveLinear(eqs, u);
  ASSERT_EQ(sol.values.size(), 3u);
  ASSERT_EQ(sol.pivot_order.size(), 3u);
  EXPECT_EQ(sol.pivot_order[0], 1);  // row 0's entry is identically zero
  // Reported denominators are exactly the divisions in the solution.
  std::unordered_set<Expr> reported;
  for (const Denominator& d : sol.denominators) {
    EXPECT_TRUE(reported.insert(d.expr).second) << "duplicate " << d.expr.ToString();
    EXPECT_EQ(d.origin.rfind("pivot ", 0), 0u);
  }
  EXPECT_EQ(reported, DivisionBases(sol.values));
  EXPECT_EQ(sol.denominators[0].expr, y + 1);
  EXPECT_EQ(sol.denominators[0].origin, "pivot 0 (unknown su1)");
  // A u = b at random points.
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> dist(-1.0, 1.0);
  for (int k = 0; k < 10; ++k) {
    Environment<double> env{{x, dist(rng)}, {y, dist(rng)}, {t, dist(rng)}};
    for (int j = 0; j < 3; ++j) env[u[static_cast<std::size_t>(j)]] = Evaluate(sol.values[static_cast<std::size_t>(j)], env);
    for (const Expr& e : eqs) EXPECT_NEAR(Evaluate(e, env), 0.0, 1e-9);
  }
}

TEST(symbolic_solve, AssumptionsSteerPivots) {
  Expr u1 = Expr::Symbol("sv1"), u2 = Expr::Symbol("sv2");
  // With x == y the (0,0) entry vanishes, so row 1 must pivot.
  std::vector<Expr> eqs = {(x - y) * u1 + u2 - 1, u1 + 2 * u2 - x};
  std::vector<Expr> u = {u1, u2};
  ZeroTestOptions assume;
  assume.assumptions = {{x, y}};
  LinearSolution free = SolveLinear(eqs, u);
  EXPECT_EQ(free.pivot_order[0], 0);
  LinearSolution tied = SolveLinear(eqs, u, assume);
  EXPECT_EQ(tied.pivot_order[0], 1);
  Environment<double> env{{x, 0.7}, {y, 0.7}};
  double v1 = Evaluate(tied.values[0], env), v2 = Evaluate(tied.values[1], env);
  EXPECT_NEAR(v2, 1.0, 1e-12);
  EXPECT_NEAR(v1 + 2 * v2, 0.7, 1e-12);
}

TEST(symbolic_solve, SingularAndMalformedSystemsThrow) {
  Expr u1 = Expr::Symbol("sw1"), u2 = Expr::Symbol("sw2");
  std::vector<Expr> u = {u1, u2};
  // Second row is (sin^2 + cos^2) times the first: singular, not structurally.
  std::vector<Expr> singular = {x * u1 + y * u2 - 1, (square(sin(x)) + square(cos(x))) * (x * u1 + y * u2) - 2};
  try {
    SolveLinear(singular, u);
    ADD_FAILURE() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("singular system"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("sw2"), std::string::npos) << e.what();
  }
  std::vector<Expr> nonlinear = {u1 * u2 - 1, u1 + u2};
  EXPECT_THROW(SolveLinear(nonlinear, u), std::invalid_argument);
  std::vector<Expr> one = {u1 - 1};
  EXPECT_THROW(SolveLinear(one, u), std::invalid_argument);
  std::vector<Expr> twice = {u1, u1};
  std::vector<Expr> eq2 = {u1 - 1, u1 + 1};
  EXPECT_THROW(SolveLinear(eq2, twice), std::invalid_argument);
}

}  // namespace
}  // namespace bipedgen::symbolic
