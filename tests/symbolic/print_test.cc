// Expr::ToString (the rope printer of expr.cc) against a reference printer
// that builds every node's text as a full string, cut per node at 8192
// characters: the specification the rope printer must match byte for byte,
// on random expressions, deep chains, wide shared sums and texts long enough
// to be cut at several levels. Also the zero test's structural fast path and
// the dense node maps.
#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <string>
#include <unordered_map>
#include <vector>

#include <bipedgen/derive/symbolic/expr.h>
#include <bipedgen/derive/symbolic/print.h>
#include <bipedgen/derive/symbolic/traversal.h>
#include <bipedgen/derive/symbolic/zero_test.h>
#include "random_expr.h"

namespace bipedgen::symbolic {
namespace {

constexpr int kSum = 1, kProduct = 2, kPower = 3, kAtom = 4;
constexpr std::size_t kCut = 8192;

struct Printed {
  std::string text;
  int prec = kAtom;
};

bool HasCoefficient(Expr e) { return e.kind() == Kind::kMul && e.args()[0].is_constant(); }
bool Negative(Expr c) { return c.is_rational() ? c.numerator() < 0 : c.constant_value() < 0; }

std::string Shortest(double v) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

// The straightforward printer: each node's full text, sorted operands, cut.
class ReferencePrinter {
 public:
  std::string Text(Expr root) {
    PostOrder(std::span<const Expr>(&root, 1), [&](Expr e) {
      if (memo_.count(e)) return;
      Printed p = Node(e);
      if (p.text.size() > kCut) {
        p.text.resize(kCut);
        p.text += "...";
      }
      memo_.emplace(e, std::move(p));
    });
    return memo_.at(root).text;
  }

 private:
  const Printed& Of(Expr e) const { return memo_.at(e); }

  static std::string Paren(const Printed& p, int min_prec) { return p.prec >= min_prec ? p.text : "(" + p.text + ")"; }

  static Printed Constant(Expr c) {
    if (c.is_rational()) {
      if (c.denominator() == 1) return {std::to_string(c.numerator()), c.numerator() < 0 ? kSum : kAtom};
      return {std::to_string(c.numerator()) + "/" + std::to_string(c.denominator()),
              c.numerator() < 0 ? kSum : kProduct};
    }
    return {Shortest(c.constant_value()), c.constant_value() < 0 ? kSum : kAtom};
  }

  static std::string Join(std::vector<std::string> parts) {
    std::sort(parts.begin(), parts.end());
    std::string out;
    for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? "*" : "") + parts[i];
    return out;
  }

  // coef >= 0
  std::string Product(Expr coef, std::span<const Expr> factors) const {
    std::vector<std::string> num, den;
    for (const Expr& f : factors) {
      if (f.kind() == Kind::kPow && f.exponent() < 0) {
        std::string base = Paren(Of(f.args()[0]), kAtom);
        den.push_back(f.exponent() == -1 ? base : base + "^" + std::to_string(-f.exponent()));
      } else {
        num.push_back(Paren(Of(f), kProduct));
      }
    }
    std::string num_text = Join(num), den_text = Join(den), coef_num, coef_den;
    if (coef.is_rational()) {
      if (coef.numerator() != 1) coef_num = std::to_string(coef.numerator());
      if (coef.denominator() != 1) coef_den = std::to_string(coef.denominator());
    } else {
      coef_num = Shortest(coef.constant_value());
    }
    if (!coef_num.empty()) num_text = num_text.empty() ? coef_num : coef_num + "*" + num_text;
    if (num_text.empty()) num_text = "1";
    if (!coef_den.empty()) den_text = den_text.empty() ? coef_den : coef_den + "*" + den_text;
    if (den_text.empty()) return num_text;
    bool single = den.size() + (coef_den.empty() ? 0 : 1) == 1;
    return num_text + "/" + (single ? den_text : "(" + den_text + ")");
  }

  Printed Node(Expr e) const {
    auto args = e.args();
    switch (e.kind()) {
      case Kind::kConstant:
        return Constant(e);
      case Kind::kSymbol:
        return {std::string(e.symbol_name()), kAtom};
      case Kind::kAdd: {
        std::vector<std::pair<std::string, bool>> terms;
        std::string constant;
        bool constant_negative = false;
        for (const Expr& a : args) {
          if (a.is_constant()) {
            constant_negative = Negative(a);
            constant = Constant(abs(a)).text;
          } else if (HasCoefficient(a) && Negative(a.args()[0])) {
            terms.emplace_back(Product(abs(a.args()[0]), a.args().subspan(1)), true);
          } else {
            terms.emplace_back(Of(a).text, false);
          }
        }
        std::sort(terms.begin(), terms.end());
        if (!constant.empty()) terms.emplace_back(constant, constant_negative);
        std::string out;
        for (std::size_t i = 0; i < terms.size(); ++i) {
          if (i == 0) {
            out = terms[i].second ? "-" + terms[i].first : terms[i].first;
          } else {
            out += (terms[i].second ? " - " : " + ") + terms[i].first;
          }
        }
        return {out, kSum};
      }
      case Kind::kMul: {
        Expr coef = HasCoefficient(e) ? args[0] : Expr(1);
        auto factors = HasCoefficient(e) ? args.subspan(1) : args;
        std::string text = Product(abs(coef), factors);
        if (Negative(coef)) return {"-" + text, kSum};
        return {text, kProduct};
      }
      case Kind::kPow: {
        std::string base = Paren(Of(args[0]), kAtom);
        if (e.exponent() > 0) return {base + "^" + std::to_string(e.exponent()), kPower};
        if (e.exponent() == -1) return {"1/" + base, kProduct};
        return {"1/" + base + "^" + std::to_string(-e.exponent()), kProduct};
      }
      case Kind::kSin: return {"sin(" + Of(args[0]).text + ")", kAtom};
      case Kind::kCos: return {"cos(" + Of(args[0]).text + ")", kAtom};
      case Kind::kSqrt: return {"sqrt(" + Of(args[0]).text + ")", kAtom};
      case Kind::kAbs: return {"abs(" + Of(args[0]).text + ")", kAtom};
      case Kind::kLess: return {"(" + Of(args[0]).text + " < " + Of(args[1]).text + ")", kAtom};
      case Kind::kSelect:
        return {"select(" + Of(args[0]).text + ", " + Of(args[1]).text + ", " + Of(args[2]).text + ")", kAtom};
    }
    return {};
  }

  std::unordered_map<Expr, Printed> memo_;
};

void ExpectSameText(Expr e) {
  ReferencePrinter reference;
  EXPECT_EQ(e.ToString(), reference.Text(e));
}

TEST(symbolic_print, RandomExpressionsMatchTheReferencePrinter) {
  testing::RandomExprGenerator gen(20240611);
  for (int i = 0; i < 300; ++i) ExpectSameText(gen.Make(2 + i % 5).expr);
}

TEST(symbolic_print, CutTextsMatchTheReferencePrinter) {
  // A rotation chain: texts nest deeply, are shared and are cut at several
  // levels; the sums' terms share long prefixes.
  std::vector<Expr> r = {Expr(1), Expr(0), Expr(0), Expr(1)};
  std::vector<Expr> positions;
  Expr p = Expr(0);
  for (int k = 0; k < 40; ++k) {
    Expr q = Expr::Symbol("pq" + std::to_string(k));
    Expr c = cos(q), s = sin(q);
    r = {r[0] * c - r[1] * s, r[0] * s + r[1] * c, r[2] * c - r[3] * s, r[2] * s + r[3] * c};
    p = p + Expr::Symbol("pl" + std::to_string(k)) * r[1] + Expr::Rational(1, 3) * r[2];
    positions.push_back(p);
  }
  Expr quotient = positions.back() / (positions[20] + 2);
  for (Expr e : {r[0], r[3], positions[10], positions.back(), quotient, sqrt(abs(quotient) + 1),
                 select(less(positions[5], positions[6]), -positions[7], positions[8] * positions[9])}) {
    ExpectSameText(e);
  }
  EXPECT_GT(positions.back().ToString().size(), 8192u);
  EXPECT_EQ(positions.back().ToString().substr(8192), "...");
}

TEST(symbolic_print, SharedPrinterMatchesFreshOnes) {
  testing::RandomExprGenerator gen(77);
  detail::TextPrinter shared;
  std::vector<Expr> exprs;
  for (int i = 0; i < 50; ++i) exprs.push_back(gen.Make(4).expr);
  for (int i = 0; i < 50; ++i) exprs.push_back(exprs[static_cast<std::size_t>(i)] * exprs[static_cast<std::size_t>(49 - i)]);
  for (const Expr& e : exprs) EXPECT_EQ(shared.Text(e), e.ToString());
}

TEST(symbolic_print, DeepChainsPrintWithoutRecursion) {
  Expr x = Expr::Symbol("deep_x");
  Expr e = x;
  for (int i = 0; i < 3000; ++i) e = i % 2 ? sin(e) + x : cos(e) * 3;
  ExpectSameText(e);  // the reference holds 8 KiB per node: keep it to 3000
  for (int i = 0; i < 100000; ++i) e = i % 2 ? sin(e) + x : cos(e) * 3;
  EXPECT_EQ(e.ToString().size(), 8195u);
}

TEST(symbolic_zero_test, SumsThatCancelAfterDistributingCoefficients) {
  Expr a = Expr::Symbol("za"), b = Expr::Symbol("zb"), c = Expr::Symbol("zc");
  Expr u = a * sin(b) + c, v = square(b) - 3 * a;
  // (u - v) + (v - u) keeps u and v whole on one side and flattened on the
  // other, so it is not structurally 0; it is once -1 is distributed.
  Expr f = (u - v) + (v - u) * Expr(1);
  Expr g = (u - v) + (-1) * (u - v + 0 * a);
  for (Expr e : {Expr(u - v) + (v - u), 2 * (u + v) - (2 * u + 2 * v), Expr::Rational(1, 3) * (u - v) - (u - v) / 3, f, g}) {
    ZeroTestResult r = TestZero(e);
    EXPECT_TRUE(r.identically_zero) << e.ToString() << ": " << r.reason;
  }
  ZeroTestResult r = TestZero(2 * (u + v) - (2 * u + 2 * v));
  EXPECT_EQ(r.samples_used, 0) << r.reason;  // decided without sampling
  // Not zero: the fast path does not decide, sampling does.
  ZeroTestResult miss = TestZero(2 * (u + v) - (2 * u + 2 * v) + Expr(1e-9) * a);
  EXPECT_FALSE(miss.identically_zero);
  EXPECT_GT(miss.samples_used, 0);
}

TEST(symbolic_traversal, NodeMapsGrowWithThePoolAndForgetBetweenUses) {
  Expr x = Expr::Symbol("nm_x");
  {
    NodeMap<Expr> map;
    map.set(x, x);
    Expr e = x;
    for (int i = 0; i < 40000; ++i) {  // ids past the map's first reservation
      e = sin(e) + x;
      map.set(e, x);
    }
    EXPECT_TRUE(map.contains(e));
    EXPECT_EQ(map.at(e), x);
  }
  NodeMap<Expr> fresh;  // recycled storage: nothing carried over
  EXPECT_FALSE(fresh.contains(x));
  NodeSet set;
  EXPECT_TRUE(set.insert(x));
  EXPECT_FALSE(set.insert(x));
  EXPECT_TRUE(set.contains(x));
}

}  // namespace
}  // namespace bipedgen::symbolic
