#include <bipedgen/derive/symbolic/evaluate.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include <bipedgen/derive/symbolic/traversal.h>

namespace bipedgen::symbolic {
namespace {

template <typename T>
T IntegerPower(T x, int n) {
  bool invert = n < 0;
  unsigned m = invert ? 0u - static_cast<unsigned>(n) : static_cast<unsigned>(n);
  T result = T(1);
  T base = x;
  while (m) {
    if (m & 1u) result *= base;
    m >>= 1;
    if (m) base *= base;
  }
  return invert ? T(1) / result : result;
}

template <typename T>
T Constant(Expr e) {
  if constexpr (std::is_same_v<T, long double>) {
    return e.constant_value_long();
  } else {
    return static_cast<T>(e.constant_value());
  }
}

template <typename T>
std::vector<T> EvaluateAll(std::span<const Expr> fs, const Environment<T>& env) {
  NodeMap<T> value;
  PostOrder(fs, [&](Expr e) {
    auto args = e.args();
    auto v = [&](std::size_t i) { return value.at(args[i]); };
    T r{};
    switch (e.kind()) {
      case Kind::kConstant:
        r = Constant<T>(e);
        break;
      case Kind::kSymbol: {
        auto it = env.find(e);
        if (it == env.end()) {
          throw std::invalid_argument(fmt::format(
              "Evaluate: symbol '{}' is not bound in the environment (hint: FreeSymbols lists the "
              "symbols an expression needs)",
              e.symbol_name()));
        }
        r = it->second;
        break;
      }
      case Kind::kAdd:
        r = v(0);
        for (std::size_t i = 1; i < args.size(); ++i) r += v(i);
        break;
      case Kind::kMul:
        r = v(0);
        for (std::size_t i = 1; i < args.size(); ++i) r *= v(i);
        break;
      case Kind::kPow:
        r = IntegerPower(v(0), e.exponent());
        break;
      case Kind::kSin:
        r = std::sin(v(0));
        break;
      case Kind::kCos:
        r = std::cos(v(0));
        break;
      case Kind::kSqrt:
        r = std::sqrt(v(0));
        break;
      case Kind::kAbs:
        r = std::abs(v(0));
        break;
      case Kind::kLess:
        r = v(0) < v(1) ? T(1) : T(0);
        break;
      case Kind::kSelect:
        r = v(0) != T(0) ? v(1) : v(2);
        break;
    }
    value.set(e, r);
  });
  std::vector<T> out;
  out.reserve(fs.size());
  for (const Expr& f : fs) out.push_back(value.at(f));
  return out;
}

}  // namespace

double Evaluate(Expr f, const Environment<double>& env) {
  return EvaluateAll<double>(std::span<const Expr>(&f, 1), env)[0];
}

long double EvaluateLong(Expr f, const Environment<long double>& env) {
  return EvaluateAll<long double>(std::span<const Expr>(&f, 1), env)[0];
}

std::vector<double> Evaluate(std::span<const Expr> fs, const Environment<double>& env) {
  return EvaluateAll<double>(fs, env);
}

std::vector<long double> EvaluateLong(std::span<const Expr> fs, const Environment<long double>& env) {
  return EvaluateAll<long double>(fs, env);
}

std::vector<Expr> FreeSymbols(std::span<const Expr> fs) {
  std::vector<Expr> symbols;
  PostOrder(fs, [&](Expr e) {
    if (e.is_symbol()) symbols.push_back(e);
  });
  std::sort(symbols.begin(), symbols.end(),
            [](Expr a, Expr b) { return a.symbol_name() < b.symbol_name(); });
  return symbols;
}

std::vector<Expr> FreeSymbols(Expr f) { return FreeSymbols(std::span<const Expr>(&f, 1)); }

int Depth(Expr f) {
  NodeMap<int> depth;
  PostOrder(std::span<const Expr>(&f, 1), [&](Expr e) {
    int d = 0;
    for (const Expr& a : e.args()) d = std::max(d, depth.at(a) + 1);
    depth.set(e, d);
  });
  return depth.at(f);
}

std::size_t DagSize(std::span<const Expr> fs) {
  std::size_t n = 0;
  PostOrder(fs, [&](Expr) { ++n; });
  return n;
}

}  // namespace bipedgen::symbolic
