#include <bipedgen/derive/symbolic/zero_test.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include <bipedgen/derive/symbolic/evaluate.h>
#include <bipedgen/derive/symbolic/traversal.h>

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

// Value and running error bound of every node of the DAG of f, children first.
// The DAG is flattened once into an array of operations on positions, so each
// sample is one tight pass without look-ups.
class BoundEvaluator {
 public:
  explicit BoundEvaluator(Expr f) {
    std::vector<Expr> order = TopologicalOrder(std::span<const Expr>(&f, 1));
    NodeMap<std::uint32_t> position;
    ops_.reserve(order.size());
    for (std::size_t i = 0; i < order.size(); ++i) {
      Expr e = order[i];
      position.set(e, static_cast<std::uint32_t>(i));
      Op op;
      op.kind = e.kind();
      op.first = static_cast<std::uint32_t>(args_.size());
      op.count = static_cast<std::uint32_t>(e.args().size());
      for (const Expr& a : e.args()) args_.push_back(position.at(a));
      switch (e.kind()) {
        case Kind::kConstant:
          op.payload = static_cast<std::int32_t>(constants_.size());
          constants_.push_back(e.constant_value_long());
          op.exact = !e.is_rational() || IsDyadic(e.denominator());
          break;
        case Kind::kSymbol:
          op.payload = static_cast<std::int32_t>(symbols_.size());
          symbols_.push_back(e);
          break;
        case Kind::kPow:
          op.payload = e.exponent();
          break;
        default:
          break;
      }
      ops_.push_back(op);
    }
    values_.resize(ops_.size());
  }

  // In order of first use; Run takes their values in this order.
  const std::vector<Expr>& symbols() const { return symbols_; }

  Sample Run(const std::vector<long double>& point) {
    for (std::size_t i = 0; i < ops_.size(); ++i) values_[i] = Node(ops_[i], point);
    return values_.back();
  }

 private:
  struct Op {  // 16 bytes
    Kind kind = Kind::kConstant;
    bool exact = false;         // constants: no rounding in the value
    std::int32_t payload = 0;   // kPow: exponent; kSymbol: index into the point; kConstant: into constants_
    std::uint32_t first = 0;    // args_[first, first + count): the children's positions
    std::uint32_t count = 0;
  };

  const Sample& Arg(const Op& op, std::size_t i) const { return values_[args_[op.first + i]]; }

  Sample Node(const Op& op, const std::vector<long double>& point) {
    switch (op.kind) {
      case Kind::kConstant: {
        long double c = constants_[static_cast<std::size_t>(op.payload)];
        return {c, op.exact ? 0.0L : std::fabs(c)};
      }
      case Kind::kSymbol:
        return {point[static_cast<std::size_t>(op.payload)], 0.0L};
      case Kind::kAdd: {
        long double s = Arg(op, 0).value, bound = Arg(op, 0).bound;
        for (std::size_t i = 1; i < op.count; ++i) {
          s += Arg(op, i).value;
          bound += Arg(op, i).bound + std::fabs(s);
        }
        return {s, bound};
      }
      case Kind::kMul: {
        std::size_t k = op.count;
        std::vector<long double>& suffix = scratch_;  // [i]: the product of |a_j| for j >= i
        if (suffix.size() < k + 1) suffix.resize(k + 1);  // every product, every sample: no refill
        suffix[k] = 1.0L;
        for (std::size_t i = k; i-- > 0;) suffix[i] = suffix[i + 1] * std::fabs(Arg(op, i).value);
        long double p = 1.0L, prefix = 1.0L, bound = 0.0L;
        for (std::size_t i = 0; i < k; ++i) {
          const Sample& a = Arg(op, i);
          bound += a.bound * prefix * suffix[i + 1];
          prefix *= std::fabs(a.value);
          p *= a.value;
        }
        return {p, bound + static_cast<long double>(k - 1) * std::fabs(p)};
      }
      case Kind::kPow: {
        const Sample& b = Arg(op, 0);
        int n = op.payload;
        long double v = std::pow(b.value, n);
        long double an = std::fabs(static_cast<long double>(n));
        return {v, an * std::fabs(std::pow(b.value, n - 1)) * b.bound + an * std::fabs(v)};
      }
      case Kind::kSin: {
        const Sample& a = Arg(op, 0);
        long double v = std::sin(a.value);
        return {v, std::fabs(std::cos(a.value)) * a.bound + std::fabs(v)};
      }
      case Kind::kCos: {
        const Sample& a = Arg(op, 0);
        long double v = std::cos(a.value);
        return {v, std::fabs(std::sin(a.value)) * a.bound + std::fabs(v)};
      }
      case Kind::kSqrt: {
        const Sample& a = Arg(op, 0);
        long double v = std::sqrt(a.value);
        return {v, (a.bound > 0 ? a.bound / (2 * v) : 0.0L) + v};
      }
      case Kind::kAbs:
        return {std::fabs(Arg(op, 0).value), Arg(op, 0).bound};
      case Kind::kLess:
        return {Arg(op, 0).value < Arg(op, 1).value ? 1.0L : 0.0L, 0.0L};
      case Kind::kSelect:
        return Arg(op, 0).value != 0 ? Arg(op, 1) : Arg(op, 2);
    }
    throw std::logic_error("symbolic: unknown node kind in TestZero");
  }

  std::vector<Op> ops_;
  std::vector<long double> constants_;
  std::vector<std::uint32_t> args_;
  std::vector<Expr> symbols_;
  std::vector<Sample> values_;
  std::vector<long double> scratch_;
};

// Whether g is zero once numeric coefficients are distributed over sums
// (c*(a + b) -> c*a + c*b, recursively) and like terms are collected, all in
// exact rational arithmetic: then it is exactly zero, with no sampling. Sums
// that cancel only after such a distribution are common (a difference taken
// in the other orientation: (x - y) + (y - x) with x, y sums). Gives up (false)
// past kMaxTerms expanded terms or on a coefficient that is not rational.
bool LinearlyZero(Expr g) {
  constexpr std::size_t kMaxTerms = 4096;
  struct Item {
    Expr e;
    Expr coef;
  };
  std::vector<Item> stack = {{g, Expr(1)}};
  std::vector<Item> collected;  // distinct terms with their summed coefficients
  NodeMap<std::uint32_t> index;
  std::size_t expanded = 0;
  while (!stack.empty()) {
    Item it = stack.back();
    stack.pop_back();
    if (++expanded > kMaxTerms) return false;
    Expr term = it.e;
    Expr coef = it.coef;
    if (term.kind() == Kind::kMul && term.args()[0].is_constant()) {
      SplitCoefficient split = SplitCoeff(term);
      if (!split.coefficient.is_rational()) return false;
      coef = coef * split.coefficient;
      term = split.rest;
    }
    if (term.kind() == Kind::kAdd) {
      for (const Expr& a : term.args()) stack.push_back({a, coef});
      continue;
    }
    if (term.is_constant()) {  // c * k: a term of the constant 1
      if (!term.is_rational()) return false;
      coef = coef * term;
      term = Expr(1);
    }
    if (!coef.is_rational()) return false;  // exact arithmetic overflowed to double
    if (const std::uint32_t* i = index.find(term)) {
      Expr& sum = collected[*i].coef;
      sum = sum + coef;
      if (!sum.is_rational()) return false;
    } else {
      index.set(term, static_cast<std::uint32_t>(collected.size()));
      collected.push_back({term, coef});
    }
  }
  return std::all_of(collected.begin(), collected.end(), [](const Item& i) { return i.coef.IsZero(); });
}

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
  if (g.kind() == Kind::kAdd && LinearlyZero(g)) {
    result.identically_zero = true;
    result.reason = "structurally zero once numeric coefficients are distributed over sums";
    return result;
  }
  BoundEvaluator evaluator(g);
  // Symbols are drawn in name order; the evaluator reads them in its own.
  const std::vector<Expr>& used = evaluator.symbols();
  std::vector<std::uint32_t> by_name(used.size());
  for (std::uint32_t i = 0; i < by_name.size(); ++i) by_name[i] = i;
  std::sort(by_name.begin(), by_name.end(),
            [&](std::uint32_t a, std::uint32_t b) { return used[a].symbol_name() < used[b].symbol_name(); });
  std::vector<const SymbolRange*> range(used.size(), nullptr);
  for (std::size_t i = 0; i < used.size(); ++i) {
    auto it = options.ranges.find(used[i]);
    if (it != options.ranges.end()) range[i] = &it->second;
  }
  std::uint64_t state = options.seed;
  std::vector<long double> point(used.size());
  int draws = 0;
  const int max_draws = 4 * options.samples + 16;
  while (result.samples_used < options.samples && draws < max_draws) {
    ++draws;
    for (std::uint32_t s : by_name) {
      double x = 0;
      if (range[s]) {
        x = range[s]->lo + (range[s]->hi - range[s]->lo) * Uniform(state);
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
