#include <bipedgen/derive/symbolic/number.h>

#include <array>
#include <bit>
#include <cstdint>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

namespace bipedgen::symbolic::internal {

Int128 Gcd(Int128 a, Int128 b) {
  if (a < 0) a = -a;
  if (b < 0) b = -b;
  while (b != 0) {
    Int128 t = a % b;
    a = b;
    b = t;
  }
  return a;
}

// num/den reduced; falls back to a double when it does not fit in int64.
Number Normalise(Int128 num, Int128 den) {
  if (den == 0) throw std::invalid_argument("symbolic: division by the constant zero");
  if (den < 0) {
    num = -num;
    den = -den;
  }
  Int128 g = Gcd(num, den);
  if (g > 1) {
    num /= g;
    den /= g;
  }
  constexpr Int128 kMax = std::numeric_limits<std::int64_t>::max();
  if (num == 0) return ExactRational(0, 1);
  if (num >= -kMax && num <= kMax && den <= kMax) {
    // A dyadic value past the decimal range is an exact double: keep one node
    // per value by giving it the double form FromDouble would give.
    constexpr Int128 kExact = Int128{1} << 53;
    if (den > kMaxDecimalDenominator && (den & (den - 1)) == 0 && num < kExact && num > -kExact) {
      return FromDouble(std::ldexp(static_cast<double>(num), -std::countr_zero(static_cast<std::uint64_t>(den))));
    }
    return ExactRational(static_cast<std::int64_t>(num), static_cast<std::int64_t>(den));
  }
  return FromDouble(static_cast<double>(static_cast<long double>(num) / static_cast<long double>(den)));
}

namespace {

// A double as the integer it is, or as the small rational (q <= 10^6) whose
// nearest double it is (decimal literals, small dyadics), or as itself.
Number ConvertDouble(double v) {
  if (!std::isfinite(v)) {
    throw std::invalid_argument(fmt::format("symbolic: non-finite constant {}", v));
  }
  if (v == 0.0) return ExactRational(0, 1);
  int e = 0;
  double m = std::frexp(v, &e);  // v = m * 2^e, 0.5 <= |m| < 1
  auto mi = static_cast<std::int64_t>(std::ldexp(m, 53));
  e -= 53;
  while (e < 0 && (mi % 2) == 0) {
    mi /= 2;
    ++e;
  }
  if (e >= 0) {
    int bits = std::bit_width(static_cast<std::uint64_t>(mi < 0 ? -mi : mi));
    if (bits + e <= 62) return ExactRational(mi * (std::int64_t{1} << e), 1);
  }
  double a = std::fabs(v);
  if (a >= 1e-7 && a <= 1e9) {
    // Convergents of the continued fraction; any p/q (q <= 10^6) whose nearest
    // double is v is one of them (Legendre), so the first match is the simplest.
    long double x = a;
    std::int64_t h0 = 0, h1 = 1, k0 = 1, k1 = 0;
    for (int iter = 0; iter < 64; ++iter) {
      long double ip = std::floor(x);
      if (ip > 1e15L) break;
      auto ai = static_cast<std::int64_t>(ip);
      std::int64_t h2 = ai * h1 + h0;
      std::int64_t k2 = ai * k1 + k0;
      if (k2 > kMaxDecimalDenominator) break;
      if (static_cast<double>(h2) / static_cast<double>(k2) == a) {
        return ExactRational(v < 0 ? -h2 : h2, k2);
      }
      long double frac = x - ip;
      if (frac == 0.0L) break;
      x = 1.0L / frac;
      h0 = h1;
      h1 = h2;
      k0 = k1;
      k1 = k2;
    }
  }
  return Number{false, 0, 1, v};
}

// The last conversions, by the double's bits. Folding constants converts the
// same few values over and over (a general robot's axis and length products,
// none of them small rationals, each a full continued fraction in long
// double); the conversion is a function of the bits alone.
class ConversionCache {
 public:
  const Number* Find(std::uint64_t bits) const {
    const Entry& e = entries_[Slot(bits)];
    return e.used && e.bits == bits ? &e.number : nullptr;
  }
  void Store(std::uint64_t bits, const Number& n) { entries_[Slot(bits)] = {bits, true, n}; }

 private:
  static constexpr std::size_t kSize = 1024;
  struct Entry {
    std::uint64_t bits = 0;
    bool used = false;
    Number number;
  };
  static std::size_t Slot(std::uint64_t bits) { return (bits * 0x9e3779b97f4a7c15ULL) >> 54; }  // top 10 bits
  std::array<Entry, kSize> entries_{};
};

}  // namespace

Number FromDouble(double v) {
  if (v == 0.0 || !std::isfinite(v)) return ConvertDouble(v);  // 0, -0 and the error: not cached
  thread_local std::unique_ptr<ConversionCache> cache;  // made on a thread's first conversion
  if (!cache) cache = std::make_unique<ConversionCache>();
  const auto bits = std::bit_cast<std::uint64_t>(v);
  if (const Number* n = cache->Find(bits)) return *n;
  const Number n = ConvertDouble(v);
  cache->Store(bits, n);
  return n;
}

Number NegNumber(const Number& a) { return MulNumbers(a, ExactRational(-1, 1)); }

Number AbsNumber(const Number& a) { return IsNegative(a) ? NegNumber(a) : a; }

Number InvNumber(const Number& a) {
  if (IsZeroNumber(a)) throw std::invalid_argument("symbolic: division by the constant zero");
  if (a.rational) return Normalise(a.den, a.num);
  return FromDouble(1.0 / a.value);
}

Number PowNumber(Number a, int n) {
  if (n < 0) {
    a = InvNumber(a);
    n = -n;
  }
  if (a.rational && a.den == 1 && (a.num == 0 || a.num == 1 || a.num == -1)) {
    return ExactRational(a.num == -1 && n % 2 == 0 ? 1 : a.num, 1);
  }
  if (a.rational) {
    // |num| >= 2 or den >= 2 here, so the loop overflows within 63 steps.
    constexpr Int128 kMax = std::numeric_limits<std::int64_t>::max();
    Int128 num = 1, den = 1;
    bool fits = true;
    for (int i = 0; i < n && fits; ++i) {
      num *= a.num;
      den *= a.den;
      fits = num <= kMax && num >= -kMax && den <= kMax;
    }
    if (fits) return Normalise(num, den);
  }
  return FromDouble(std::pow(a.value, n));
}

}  // namespace bipedgen::symbolic::internal
