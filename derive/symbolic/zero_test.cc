#include "derive/symbolic/zero_test.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "derive/symbolic/evaluate.h"
#include "derive/symbolic/traversal.h"

namespace bipedgen::symbolic {
namespace {

constexpr long double kUnitRoundoff = LDBL_EPSILON / 2;
constexpr long double kSafety = 16;
constexpr double kDefaultLo = -2.0, kDefaultHi = 2.0, kDefaultExclusion = 1e-3;

// Platform-independent uniform draw in [0, 1).
double Uniform(std::uint64_t& state) {
  // splitmix64
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

bool IsDyadic(std::int64_t den) { return (den & (den - 1)) == 0; }

struct Sample {
  long double value;
  long double bound;
};

// Value and running error bound of every node of `order` (children first).
class BoundEvaluator {
 public:
  explicit BoundEvaluator(Expr f) : order_(TopologicalOrder(std::span<const Expr>(&f, 1))) {
    for (std::size_t i = 0; i < order_.size(); ++i) position_.set(order_[i], static_cast<std::uint32_t>(i));
    for (const Expr& e : order_) {
      if (e.is_symbol()) symbols_.push_back(e);
    }
    values_.resize(order_.size());
  }

  const std::vector<Expr>& symbols() const { return symbols_; }

  Sample Run(const std::unordered_map<Expr, long double>& point) {
    for (std::size_t i = 0; i < order_.size(); ++i) values_[i] = Node(order_[i], point);
    return values_.back();
  }

 private:
  const Sample& Of(Expr e) const { return values_[position_.at(e)]; }

  Sample Node(Expr e, const std::unordered_map<Expr, long double>& point) {
    auto args = e.args();
    switch (e.kind()) {
      case Kind::kConstant: {
        long double v = e.constant_value_long();
        bool exact = !e.is_rational() || IsDyadic(e.denominator());
        return {v, exact ? 0.0L : std::fabs(v)};
      }
      case Kind::kSymbol:
        return {point.at(e), 0.0L};
      case Kind::kAdd: {
        long double s = Of(args[0]).value, bound = Of(args[0]).bound;
        for (std::size_t i = 1; i < args.size(); ++i) {
          s += Of(args[i]).value;
          bound += Of(args[i]).bound + std::fabs(s);
        }
        return {s, bound};
      }
      case Kind::kMul: {
        std::size_t k = args.size();
        std::vector<long double>& suffix = scratch_;
        suffix.assign(k + 1, 1.0L);
        for (std::size_t i = k; i-- > 0;) suffix[i] = suffix[i + 1] * std::fabs(Of(args[i]).value);
        long double p = 1.0L, prefix = 1.0L, bound = 0.0L;
        for (std::size_t i = 0; i < k; ++i) {
          const Sample& a = Of(args[i]);
          bound += a.bound * prefix * suffix[i + 1];
          prefix *= std::fabs(a.value);
          p *= a.value;
        }
        return {p, bound + static_cast<long double>(k - 1) * std::fabs(p)};
      }
      case Kind::kPow: {
        const Sample& b = Of(args[0]);
        int n = e.exponent();
        long double v = std::pow(b.value, n);
        long double an = std::fabs(static_cast<long double>(n));
        return {v, an * std::fabs(std::pow(b.value, n - 1)) * b.bound + an * std::fabs(v)};
      }
      case Kind::kSin: {
        const Sample& a = Of(args[0]);
        long double v = std::sin(a.value);
        return {v, std::fabs(std::cos(a.value)) * a.bound + std::fabs(v)};
      }
      case Kind::kCos: {
        const Sample& a = Of(args[0]);
        long double v = std::cos(a.value);
        return {v, std::fabs(std::sin(a.value)) * a.bound + std::fabs(v)};
      }
      case Kind::kSqrt: {
        const Sample& a = Of(args[0]);
        long double v = std::sqrt(a.value);
        return {v, (a.bound > 0 ? a.bound / (2 * v) : 0.0L) + v};
      }
      case Kind::kAbs:
        return {std::fabs(Of(args[0]).value), Of(args[0]).bound};
      case Kind::kLess:
        return {Of(args[0]).value < Of(args[1]).value ? 1.0L : 0.0L, 0.0L};
      case Kind::kSelect:
        return Of(args[0]).value != 0 ? Of(args[1]) : Of(args[2]);
    }
    throw std::logic_error("symbolic: unknown node kind in TestZero");
  }

  std::vector<Expr> order_;
  std::vector<Expr> symbols_;
  NodeMap<std::uint32_t> position_;
  std::vector<Sample> values_;
  std::vector<long double> scratch_;
};

}  // namespace

ZeroTestResult TestZero(Expr f, const ZeroTestOptions& options) {
  if (options.samples < 1) {
    throw std::invalid_argument(fmt::format("TestZero: expected samples >= 1, got {}", options.samples));
  }
  for (const auto& [s, r] : options.ranges) {
    if (!(r.lo <= r.hi) || !std::isfinite(r.lo) || !std::isfinite(r.hi)) {
      throw std::invalid_argument(fmt::format("TestZero: range of '{}' is [{}, {}], expected finite lo <= hi",
                                              s.ToString(), r.lo, r.hi));
    }
  }
  Expr g = Substitute(f, options.assumptions);
  ZeroTestResult result;
  if (g.is_constant()) {
    result.identically_zero = g.IsZero();
    result.max_abs = std::fabs(g.constant_value_long());
    result.reason = result.identically_zero ? "structurally zero" : "a non-zero constant: " + g.ToString();
    return result;
  }
  BoundEvaluator evaluator(g);
  std::vector<Expr> symbols = evaluator.symbols();
  std::sort(symbols.begin(), symbols.end(), [](Expr a, Expr b) { return a.symbol_name() < b.symbol_name(); });
  std::uint64_t state = options.seed;
  std::unordered_map<Expr, long double> point;
  int draws = 0;
  const int max_draws = 4 * options.samples + 16;
  while (result.samples_used < options.samples && draws < max_draws) {
    ++draws;
    for (const Expr& s : symbols) {
      auto it = options.ranges.find(s);
      double x = 0;
      if (it != options.ranges.end()) {
        x = it->second.lo + (it->second.hi - it->second.lo) * Uniform(state);
      } else {
        do {
          x = kDefaultLo + (kDefaultHi - kDefaultLo) * Uniform(state);
        } while (std::fabs(x) < kDefaultExclusion);
      }
      point[s] = x;
    }
    Sample r = evaluator.Run(point);
    if (!std::isfinite(r.value) || !std::isfinite(r.bound)) continue;
    ++result.samples_used;
    long double a = std::fabs(r.value);
    result.max_abs = std::max(result.max_abs, a);
    result.scale = std::max(result.scale, r.bound);
    long double tolerance = kSafety * kUnitRoundoff * r.bound;
    if (a > tolerance) {
      result.identically_zero = false;
      result.reason = fmt::format("not zero: |f| = {:.3e} > 16 u E = {:.3e} at sample {}",
                                  static_cast<double>(a), static_cast<double>(tolerance), result.samples_used);
      return result;
    }
  }
  if (result.samples_used == 0) {
    result.reason = fmt::format("no finite sample in {} draws; cannot decide (treated as not zero)", draws);
    return result;
  }
  result.identically_zero = true;
  result.reason = fmt::format("|f| <= 16 u E at all {} samples (max |f| = {:.3e}, max E = {:.3e}){}",
                              result.samples_used, static_cast<double>(result.max_abs),
                              static_cast<double>(result.scale),
                              result.samples_used < options.samples ? " (fewer finite samples than asked)" : "");
  return result;
}

}  // namespace bipedgen::symbolic
