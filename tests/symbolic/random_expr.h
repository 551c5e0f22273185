// A small random expression generator for the value and derivative tests:
// builds an Expr and, in parallel, a plain double evaluator of the same
// operations, over four symbols. Divisions, negative powers and square roots
// are given arguments bounded away from zero so both sides stay finite.
#pragma once

#include <array>
#include <cmath>
#include <functional>
#include <memory>
#include <random>

#include <bipedgen/derive/symbolic/expr.h>

namespace bipedgen::symbolic::testing {

struct RandomExpr {
  Expr expr;
  std::function<double(const std::array<double, 4>&)> eval;
};

class RandomExprGenerator {
 public:
  explicit RandomExprGenerator(std::uint64_t seed)
      : rng_(seed),
        symbols_{Expr::Symbol("ra"), Expr::Symbol("rb"), Expr::Symbol("rc"), Expr::Symbol("rd")} {}

  const std::array<Expr, 4>& symbols() const { return symbols_; }

  // with_guards: also use abs, less and select (not differentiable everywhere).
  RandomExpr Make(int depth, bool with_guards = true) {
    int choice = Pick(depth <= 0 ? 2 : (with_guards ? 14 : 11));
    switch (choice) {
      case 0: {
        int i = Pick(4);
        return {symbols_[i], [i](const auto& x) { return x[i]; }};
      }
      case 1: {
        static constexpr double kConstants[] = {2.0, -1.0, 0.5, 3.0, -0.25, 0.1, 1.0 / 3.0};
        double c = kConstants[Pick(7)];
        return {Expr(c), [c](const auto&) { return c; }};
      }
      case 2: {
        auto a = Make(depth - 1, with_guards), b = Make(depth - 1, with_guards);
        return {a.expr + b.expr, [a, b](const auto& x) { return a.eval(x) + b.eval(x); }};
      }
      case 3: {
        auto a = Make(depth - 1, with_guards), b = Make(depth - 1, with_guards);
        return {a.expr - b.expr, [a, b](const auto& x) { return a.eval(x) - b.eval(x); }};
      }
      case 4: {
        auto a = Make(depth - 1, with_guards), b = Make(depth - 1, with_guards);
        return {a.expr * b.expr, [a, b](const auto& x) { return a.eval(x) * b.eval(x); }};
      }
      case 5: {  // a / (1 + b^2)
        auto a = Make(depth - 1, with_guards), b = Make(depth - 1, with_guards);
        return {a.expr / (1 + b.expr * b.expr), [a, b](const auto& x) {
                  double bb = b.eval(x);
                  return a.eval(x) / (1 + bb * bb);
                }};
      }
      case 6: {
        auto a = Make(depth - 1, with_guards);
        return {sin(a.expr), [a](const auto& x) { return std::sin(a.eval(x)); }};
      }
      case 7: {
        auto a = Make(depth - 1, with_guards);
        return {cos(a.expr), [a](const auto& x) { return std::cos(a.eval(x)); }};
      }
      case 8: {  // sqrt(0.5 + a^2)
        auto a = Make(depth - 1, with_guards);
        return {sqrt(0.5 + square(a.expr)), [a](const auto& x) {
                  double v = a.eval(x);
                  return std::sqrt(0.5 + v * v);
                }};
      }
      case 9: {
        auto a = Make(depth - 1, with_guards);
        int n = 2 + Pick(2);
        return {pow(a.expr, n), [a, n](const auto& x) { return std::pow(a.eval(x), n); }};
      }
      case 10: {  // (2 + cos a)^-2
        auto a = Make(depth - 1, with_guards);
        return {pow(2 + cos(a.expr), -2), [a](const auto& x) {
                  double v = 2 + std::cos(a.eval(x));
                  return 1.0 / (v * v);
                }};
      }
      case 11: {
        auto a = Make(depth - 1, with_guards);
        return {abs(a.expr), [a](const auto& x) { return std::abs(a.eval(x)); }};
      }
      case 12: {
        auto a = Make(depth - 1, with_guards), b = Make(depth - 1, with_guards);
        return {less(a.expr, b.expr), [a, b](const auto& x) { return a.eval(x) < b.eval(x) ? 1.0 : 0.0; }};
      }
      default: {
        auto c = Make(depth - 1, with_guards), a = Make(depth - 1, with_guards),
             b = Make(depth - 1, with_guards);
        Expr cond = less(c.expr, Expr(0.3));
        return {select(cond, a.expr, b.expr), [a, b, c](const auto& x) {
                  return c.eval(x) < 0.3 ? a.eval(x) : b.eval(x);
                }};
      }
    }
  }

  std::array<double, 4> Point() {
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    return {u(rng_), u(rng_), u(rng_), u(rng_)};
  }

 private:
  int Pick(int n) { return static_cast<int>(rng_() % static_cast<std::uint64_t>(n)); }

  std::mt19937_64 rng_;
  std::array<Expr, 4> symbols_;
};

}  // namespace bipedgen::symbolic::testing
