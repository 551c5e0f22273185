#include "derive/symbolic/expr.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <deque>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "derive/symbolic/small_vec.h"
#include "derive/symbolic/traversal.h"

namespace bipedgen::symbolic {

using detail::Node;
using detail::SmallVec;

__extension__ typedef __int128 Int128;

class ExprFactory {
 public:
  static Expr Wrap(const Node* n) { return Expr(n); }
};

namespace {

Expr Wrap(const Node* n) { return ExprFactory::Wrap(n); }

// ---------------------------------------------------------------- numbers

// A constant's value: exact rational when possible, double otherwise. Always
// normalised (see Normalise/FromDouble) so equal values have equal fields.
struct Number {
  bool rational = true;
  std::int64_t num = 0;
  std::int64_t den = 1;
  double value = 0.0;
};

constexpr std::int64_t kMaxDecimalDenominator = 1000000;

double RationalValue(std::int64_t num, std::int64_t den) {
  constexpr std::int64_t kExact = std::int64_t{1} << 53;
  if (num > -kExact && num < kExact && den < kExact) {
    return static_cast<double>(num) / static_cast<double>(den);  // correctly rounded
  }
  return static_cast<double>(static_cast<long double>(num) / static_cast<long double>(den));
}

Number ExactRational(std::int64_t num, std::int64_t den) {
  return Number{true, num, den, RationalValue(num, den)};
}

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

Number FromDouble(double v);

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

// A double as the integer it is, or as the small rational (q <= 10^6) whose
// nearest double it is (decimal literals, small dyadics), or as itself.
Number FromDouble(double v) {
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

bool IsZeroNumber(const Number& n) { return n.rational && n.num == 0; }
bool IsOneNumber(const Number& n) { return n.rational && n.num == 1 && n.den == 1; }
bool IsNegative(const Number& n) { return n.rational ? n.num < 0 : n.value < 0; }

Number AddNumbers(const Number& a, const Number& b) {
  if (a.rational && b.rational) {
    return Normalise(Int128{a.num} * b.den + Int128{b.num} * a.den, Int128{a.den} * b.den);
  }
  return FromDouble(a.value + b.value);
}

Number MulNumbers(const Number& a, const Number& b) {
  if (a.rational && b.rational) {
    return Normalise(Int128{a.num} * b.num, Int128{a.den} * b.den);
  }
  return FromDouble(a.value * b.value);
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

// 1 if a < b.
bool LessNumbers(const Number& a, const Number& b) {
  if (a.rational && b.rational) return Int128{a.num} * b.den < Int128{b.num} * a.den;
  return a.value < b.value;
}

// ---------------------------------------------------------------- the pool

std::uint64_t Mix(std::uint64_t h, std::uint64_t v) {
  // splitmix64 finaliser over a running combination
  h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ULL;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebULL;
  h ^= h >> 31;
  return h;
}

// Hash-consing pool. Nodes live in a deque (stable addresses), argument arrays
// in a bump arena, symbol names in a deque of strings. Nothing is ever freed.
class Pool {
 public:
  static Pool& Get() {
    static Pool* pool = new Pool();  // never destroyed: Exprs may outlive statics
    return *pool;
  }

  struct Key {
    Kind kind = Kind::kConstant;
    bool rational = false;
    std::int32_t exponent = 0;
    std::int64_t num = 0;
    std::int64_t den = 1;
    double value = 0.0;
    std::string_view name;
    std::span<const Expr> args;
  };

  const Node* Intern(const Key& key) {
    std::uint64_t h = HashKey(key);
    std::size_t mask = table_.size() - 1;
    std::size_t slot = h & mask;
    while (const Node* n = table_[slot]) {
      if (n->hash == h && Matches(*n, key)) return n;
      slot = (slot + 1) & mask;
    }
    const Node* n = Create(key, h);
    table_[slot] = n;
    if (++count_ * 2 > table_.size()) Rehash();
    return n;
  }

  std::uint32_t size() const { return static_cast<std::uint32_t>(by_id_.size()); }
  const Node* ById(std::uint32_t id) const { return by_id_.at(id); }

  const Node* zero() const { return zero_; }
  const Node* one() const { return one_; }

 private:
  Pool() : table_(1 << 12, nullptr) {
    by_id_.reserve(1 << 12);
    Key z;
  z.kind = Kind::kConstant;
    z.rational = true;
    zero_ = Intern(z);
    z.num = 1;
    z.value = 1.0;
    one_ = Intern(z);
  }

  static std::uint64_t HashKey(const Key& k) {
    std::uint64_t h = Mix(0x51ed27f3a1c0ffeeULL, static_cast<std::uint64_t>(k.kind));
    switch (k.kind) {
      case Kind::kConstant:
        if (k.rational) {
          h = Mix(h, static_cast<std::uint64_t>(k.num));
          h = Mix(h, static_cast<std::uint64_t>(k.den));
        } else {
          h = Mix(h, std::bit_cast<std::uint64_t>(k.value) ^ 0xd1b54a32d192ed03ULL);
        }
        break;
      case Kind::kSymbol:
        h = Mix(h, std::hash<std::string_view>{}(k.name));
        break;
      case Kind::kPow:
        h = Mix(h, static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.exponent)));
        break;
      default:
        break;
    }
    for (const Expr& a : k.args) h = Mix(h, a.id());
    return h;
  }

  static bool Matches(const Node& n, const Key& k) {
    if (n.kind != k.kind || n.num_args != k.args.size()) return false;
    switch (k.kind) {
      case Kind::kConstant:
        if (n.rational != k.rational) return false;
        if (k.rational) return n.num == k.num && n.den == k.den;
        return std::bit_cast<std::uint64_t>(n.value) == std::bit_cast<std::uint64_t>(k.value);
      case Kind::kSymbol:
        return n.name == k.name;
      case Kind::kPow:
        if (n.exponent != k.exponent) return false;
        break;
      default:
        break;
    }
    for (std::size_t i = 0; i < k.args.size(); ++i) {
      if (!(n.args[i] == k.args[i])) return false;
    }
    return true;
  }

  const Node* Create(const Key& k, std::uint64_t h) {
    if (by_id_.size() >= std::numeric_limits<std::uint32_t>::max()) {
      throw std::logic_error("symbolic: node pool exhausted (2^32 nodes)");
    }
    Node& n = nodes_.emplace_back();
    n.kind = k.kind;
    n.rational = k.rational;
    n.exponent = k.exponent;
    n.id = static_cast<std::uint32_t>(by_id_.size());
    n.num_args = static_cast<std::uint32_t>(k.args.size());
    n.hash = h;
    n.args = k.args.empty() ? nullptr : StoreArgs(k.args);
    n.num = k.num;
    n.den = k.den;
    n.value = k.value;
    if (k.kind == Kind::kSymbol) n.name = names_.emplace_back(k.name);
    n.term_base = nullptr;
    by_id_.push_back(&n);
    return &n;
  }

  const Expr* StoreArgs(std::span<const Expr> args) {
    std::size_t bytes = args.size() * sizeof(Expr);
    if (bytes > arena_left_) {
      std::size_t chunk = std::max<std::size_t>(bytes, 1 << 16);
      arena_.push_back(std::make_unique<std::byte[]>(chunk));
      arena_next_ = arena_.back().get();
      arena_left_ = chunk;
    }
    Expr* out = std::uninitialized_copy(args.begin(), args.end(), reinterpret_cast<Expr*>(arena_next_));
    arena_next_ += bytes;
    arena_left_ -= bytes;
    return std::launder(out - args.size());
  }

  void Rehash() {
    std::vector<const Node*> table(table_.size() * 2, nullptr);
    std::size_t mask = table.size() - 1;
    for (const Node* n : table_) {
      if (!n) continue;
      std::size_t slot = n->hash & mask;
      while (table[slot]) slot = (slot + 1) & mask;
      table[slot] = n;
    }
    table_ = std::move(table);
  }

  std::vector<const Node*> table_;
  std::size_t count_ = 0;
  std::deque<Node> nodes_;
  std::deque<std::string> names_;
  std::vector<const Node*> by_id_;
  std::vector<std::unique_ptr<std::byte[]>> arena_;
  std::byte* arena_next_ = nullptr;
  std::size_t arena_left_ = 0;
  const Node* zero_ = nullptr;
  const Node* one_ = nullptr;
};

Number NumberOf(const Node* n) { return Number{n->rational, n->num, n->den, n->value}; }
Number NumberOf(Expr e) { return NumberOf(e.node()); }

Expr MakeConstant(const Number& v) {
  Pool::Key k;
  k.kind = Kind::kConstant;
  k.rational = v.rational;
  k.num = v.rational ? v.num : 0;
  k.den = v.rational ? v.den : 1;
  k.value = v.value;
  return Wrap(Pool::Get().Intern(k));
}

Expr InternOp(Kind kind, std::span<const Expr> args, std::int32_t exponent = 0) {
  Pool::Key k;
  k.kind = kind;
  k.exponent = exponent;
  k.args = args;
  return Wrap(Pool::Get().Intern(k));
}

bool HasCoefficient(Expr e) { return e.kind() == Kind::kMul && e.args()[0].is_constant(); }

// The Mul without its coefficient (cached in the node).
Expr TermBase(Expr e) {
  const Node* n = e.node();
  if (!n->term_base) {
    if (n->num_args == 2) {
      n->term_base = n->args[1].node();
    } else {
      n->term_base = InternOp(Kind::kMul, e.args().subspan(1)).node();
    }
  }
  return Wrap(n->term_base);
}

// coef * base, where base is canonical, non-constant, and not a coefficient Mul.
Expr Scale(const Number& coef, Expr base) {
  if (IsOneNumber(coef)) return base;
  SmallVec<Expr, 8> args;
  args.push_back(MakeConstant(coef));
  if (base.kind() == Kind::kMul) {
    args.append(base.args());
  } else {
    args.push_back(base);
  }
  return InternOp(Kind::kMul, args.span());
}

Expr MakeAdd(std::span<const Expr> in);
Expr MakeMul(std::span<const Expr> in);
Expr MakePow(Expr x, std::int64_t n);

struct Term {
  const Node* base;
  Number coef;
  const Node* original;  // reused when the term does not merge
};

Expr MakeAdd(std::span<const Expr> in) {
  Number constant = ExactRational(0, 1);
  SmallVec<Term, 8> terms;
  auto push = [&](Expr x) {
    if (x.is_constant()) {
      constant = AddNumbers(constant, NumberOf(x));
    } else if (HasCoefficient(x)) {
      terms.push_back({TermBase(x).node(), NumberOf(x.args()[0]), x.node()});
    } else {
      terms.push_back({x.node(), ExactRational(1, 1), x.node()});
    }
  };
  for (const Expr& x : in) {
    if (x.kind() == Kind::kAdd) {
      for (const Expr& a : x.args()) push(a);
    } else {
      push(x);
    }
  }
  std::sort(terms.begin(), terms.end(),
            [](const Term& a, const Term& b) { return a.base->id < b.base->id; });
  SmallVec<Expr, 8> out;
  for (std::size_t i = 0; i < terms.size();) {
    std::size_t j = i + 1;
    Number coef = terms[i].coef;
    while (j < terms.size() && terms[j].base == terms[i].base) {
      coef = AddNumbers(coef, terms[j].coef);
      ++j;
    }
    if (j == i + 1) {
      out.push_back(Wrap(terms[i].original));
    } else if (!IsZeroNumber(coef)) {
      out.push_back(Scale(coef, Wrap(terms[i].base)));
    }
    i = j;
  }
  if (out.empty()) return MakeConstant(constant);
  if (out.size() == 1 && IsZeroNumber(constant)) return out[0];
  std::sort(out.begin(), out.end(), ExprIdLess{});
  SmallVec<Expr, 8> args;
  if (!IsZeroNumber(constant)) args.push_back(MakeConstant(constant));
  args.append(out.span());
  return InternOp(Kind::kAdd, args.span());
}

Expr InternPow(Expr base, std::int64_t n) {
  if (n == 1) return base;
  return InternOp(Kind::kPow, std::span<const Expr>(&base, 1), static_cast<std::int32_t>(n));
}

struct Factor {
  const Node* base;
  std::int64_t exponent;
  const Node* original;
};

std::int64_t CheckedExponent(std::int64_t n) {
  if (n > std::numeric_limits<std::int32_t>::max() || n < -std::numeric_limits<std::int32_t>::max()) {
    throw std::invalid_argument(fmt::format("symbolic: exponent {} out of range", n));
  }
  return n;
}

Expr MakeMul(std::span<const Expr> in) {
  Number coef = ExactRational(1, 1);
  SmallVec<Factor, 8> factors;
  auto push = [&](Expr x) {
    if (x.is_constant()) {
      coef = MulNumbers(coef, NumberOf(x));
    } else if (x.kind() == Kind::kPow) {
      factors.push_back({x.args()[0].node(), x.exponent(), x.node()});
    } else {
      factors.push_back({x.node(), 1, x.node()});
    }
  };
  for (const Expr& x : in) {
    if (x.kind() == Kind::kMul) {
      for (const Expr& a : x.args()) push(a);
    } else {
      push(x);
    }
  }
  if (IsZeroNumber(coef)) return MakeConstant(coef);
  std::sort(factors.begin(), factors.end(),
            [](const Factor& a, const Factor& b) { return a.base->id < b.base->id; });
  SmallVec<Expr, 8> out;
  SmallVec<Expr, 4> redo;  // pow(sqrt(x), 2k) -> x^k may be any expression
  for (std::size_t i = 0; i < factors.size();) {
    std::size_t j = i + 1;
    std::int64_t exponent = factors[i].exponent;
    while (j < factors.size() && factors[j].base == factors[i].base) {
      exponent = CheckedExponent(exponent + factors[j].exponent);
      ++j;
    }
    Expr base = Wrap(factors[i].base);
    if (exponent != 0) {
      if (base.kind() == Kind::kSqrt && exponent % 2 == 0) {
        redo.push_back(MakePow(base.args()[0], exponent / 2));
      } else if (j == i + 1) {
        out.push_back(Wrap(factors[i].original));
      } else {
        out.push_back(InternPow(base, exponent));
      }
    }
    i = j;
  }
  if (!redo.empty()) {
    redo.append(out.span());
    redo.push_back(MakeConstant(coef));
    return MakeMul(redo.span());
  }
  if (out.empty()) return MakeConstant(coef);
  if (out.size() == 1 && IsOneNumber(coef)) return out[0];
  std::sort(out.begin(), out.end(), ExprIdLess{});
  SmallVec<Expr, 8> args;
  if (!IsOneNumber(coef)) args.push_back(MakeConstant(coef));
  args.append(out.span());
  return InternOp(Kind::kMul, args.span());
}

Expr MakePow(Expr x, std::int64_t n) {
  CheckedExponent(n);
  if (n == 0) return Expr(1);
  if (n == 1) return x;
  switch (x.kind()) {
    case Kind::kConstant:
      return MakeConstant(PowNumber(NumberOf(x), static_cast<int>(n)));
    case Kind::kPow:
      return MakePow(x.args()[0], CheckedExponent(std::int64_t{x.exponent()} * n));
    case Kind::kMul: {
      SmallVec<Expr, 8> parts;
      for (const Expr& a : x.args()) parts.push_back(MakePow(a, n));
      return MakeMul(parts.span());
    }
    case Kind::kSqrt:
      if (n % 2 == 0) return MakePow(x.args()[0], n / 2);
      break;
    default:
      break;
  }
  return InternPow(x, n);
}

bool HasNegativeCoefficient(Expr x) {
  return HasCoefficient(x) && IsNegative(NumberOf(x.args()[0]));
}

Expr Negate(Expr x) {
  Expr minus_one(-1);
  Expr parts[2] = {minus_one, x};
  return MakeMul(parts);
}

Expr Unary(Kind kind, Expr x) { return InternOp(kind, std::span<const Expr>(&x, 1)); }

// Integer square root when exact.
bool ExactSqrt(std::int64_t v, std::int64_t* root) {
  if (v < 0) return false;
  auto r = static_cast<std::int64_t>(std::sqrt(static_cast<long double>(v)));
  while (r > 0 && Int128{r} * r > v) --r;
  while (Int128{r + 1} * (r + 1) <= v) ++r;
  if (Int128{r} * r != v) return false;
  *root = r;
  return true;
}

// ---------------------------------------------------------------- printing

constexpr int kPrecSum = 1;
constexpr int kPrecProduct = 2;
constexpr int kPrecPower = 3;
constexpr int kPrecAtom = 4;
constexpr std::size_t kMaxPrinted = 8192;  // per node: bounds memory on shared DAGs

struct Printed {
  std::string text;
  int prec = kPrecAtom;
};

std::string ShortestDouble(double v) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

Printed PrintConstant(const Number& n) {
  if (n.rational) {
    if (n.den == 1) return {fmt::format("{}", n.num), n.num < 0 ? kPrecSum : kPrecAtom};
    return {fmt::format("{}/{}", n.num, n.den), n.num < 0 ? kPrecSum : kPrecProduct};
  }
  return {ShortestDouble(n.value), n.value < 0 ? kPrecSum : kPrecAtom};
}

void Cap(std::string& s) {
  if (s.size() > kMaxPrinted) {
    s.resize(kMaxPrinted);
    s += "...";
  }
}

std::string Paren(const Printed& p, int min_prec) {
  if (p.prec >= min_prec) return p.text;
  return "(" + p.text + ")";
}

std::string Join(std::vector<std::string>& parts, std::string_view sep) {
  std::sort(parts.begin(), parts.end());
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i) out += sep;
    out += parts[i];
  }
  return out;
}

class Printer {
 public:
  const Printed& Print(Expr root) {
    PostOrder(std::span<const Expr>(&root, 1), [&](Expr e) {
      index_.set(e, static_cast<std::uint32_t>(printed_.size()));
      printed_.push_back(PrintNode(e));
      Cap(printed_.back().text);
    });
    return printed_[index_.at(root)];
  }

 private:
  const Printed& Of(Expr e) const { return printed_[index_.at(e)]; }

  // |coef| * factors, as "a*b/(c*d)". coef must be non-negative.
  std::string Product(const Number& coef, std::span<const Expr> factors) const {
    std::vector<std::string> num, den;
    for (const Expr& f : factors) {
      if (f.kind() == Kind::kPow && f.exponent() < 0) {
        std::string base = Paren(Of(f.args()[0]), kPrecAtom);
        den.push_back(f.exponent() == -1 ? base : fmt::format("{}^{}", base, -f.exponent()));
      } else {
        num.push_back(Paren(Of(f), kPrecProduct));
      }
    }
    std::string num_text = Join(num, "*");
    std::string den_text = Join(den, "*");
    std::string coef_num, coef_den;
    if (coef.rational) {
      if (coef.num != 1) coef_num = fmt::format("{}", coef.num);
      if (coef.den != 1) coef_den = fmt::format("{}", coef.den);
    } else {
      coef_num = ShortestDouble(coef.value);
    }
    if (!coef_num.empty()) num_text = num_text.empty() ? coef_num : coef_num + "*" + num_text;
    if (num_text.empty()) num_text = "1";
    if (!coef_den.empty()) den_text = den_text.empty() ? coef_den : coef_den + "*" + den_text;
    if (den_text.empty()) return num_text;
    bool single = den.size() + (coef_den.empty() ? 0 : 1) == 1;
    return num_text + "/" + (single ? den_text : "(" + den_text + ")");
  }

  Printed PrintNode(Expr e) const {
    auto args = e.args();
    switch (e.kind()) {
      case Kind::kConstant:
        return PrintConstant(NumberOf(e));
      case Kind::kSymbol:
        return {std::string(e.symbol_name()), kPrecAtom};
      case Kind::kAdd: {
        std::vector<std::pair<std::string, bool>> terms;  // text, negative
        std::string constant;
        bool constant_negative = false;
        for (const Expr& a : args) {
          if (a.is_constant()) {
            Number c = NumberOf(a);
            constant_negative = IsNegative(c);
            constant = PrintConstant(AbsNumber(c)).text;
          } else if (HasNegativeCoefficient(a)) {
            terms.emplace_back(Product(AbsNumber(NumberOf(a.args()[0])), a.args().subspan(1)), true);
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
            out += terms[i].second ? " - " : " + ";
            out += terms[i].first;
          }
        }
        return {out, kPrecSum};
      }
      case Kind::kMul: {
        Number coef = HasCoefficient(e) ? NumberOf(args[0]) : ExactRational(1, 1);
        auto factors = HasCoefficient(e) ? args.subspan(1) : args;
        std::string text = Product(AbsNumber(coef), factors);
        if (IsNegative(coef)) return {"-" + text, kPrecSum};
        return {text, kPrecProduct};
      }
      case Kind::kPow: {
        std::string base = Paren(Of(args[0]), kPrecAtom);
        if (e.exponent() > 0) return {fmt::format("{}^{}", base, e.exponent()), kPrecPower};
        if (e.exponent() == -1) return {"1/" + base, kPrecProduct};
        return {fmt::format("1/{}^{}", base, -e.exponent()), kPrecProduct};
      }
      case Kind::kSin:
        return {"sin(" + Of(args[0]).text + ")", kPrecAtom};
      case Kind::kCos:
        return {"cos(" + Of(args[0]).text + ")", kPrecAtom};
      case Kind::kSqrt:
        return {"sqrt(" + Of(args[0]).text + ")", kPrecAtom};
      case Kind::kAbs:
        return {"abs(" + Of(args[0]).text + ")", kPrecAtom};
      case Kind::kLess:
        return {"(" + Of(args[0]).text + " < " + Of(args[1]).text + ")", kPrecAtom};
      case Kind::kSelect:
        return {"select(" + Of(args[0]).text + ", " + Of(args[1]).text + ", " + Of(args[2]).text + ")",
                kPrecAtom};
    }
    throw std::logic_error("symbolic: unknown node kind");
  }

  NodeMap<std::uint32_t> index_;
  std::vector<Printed> printed_;
};

[[noreturn]] void WrongKind(const char* what, Expr e) {
  throw std::logic_error(fmt::format("symbolic: {} called on a {} node", what, KindName(e.kind())));
}

}  // namespace

// ---------------------------------------------------------------- Expr

std::string_view KindName(Kind kind) {
  switch (kind) {
    case Kind::kConstant: return "Constant";
    case Kind::kSymbol: return "Symbol";
    case Kind::kAdd: return "Add";
    case Kind::kMul: return "Mul";
    case Kind::kPow: return "Pow";
    case Kind::kSin: return "Sin";
    case Kind::kCos: return "Cos";
    case Kind::kSqrt: return "Sqrt";
    case Kind::kAbs: return "Abs";
    case Kind::kLess: return "Less";
    case Kind::kSelect: return "Select";
  }
  return "Unknown";
}

Expr::Expr() : node_(Pool::Get().zero()) {}
Expr::Expr(double v) : node_(MakeConstant(FromDouble(v)).node_) {}
Expr::Expr(int v) : node_(v == 0 ? Pool::Get().zero() : v == 1 ? Pool::Get().one()
                                                               : MakeConstant(ExactRational(v, 1)).node_) {}

Expr Expr::Symbol(std::string_view name) {
  if (name.empty()) throw std::invalid_argument("symbolic: Expr::Symbol needs a non-empty name");
  Pool::Key k;
  k.kind = Kind::kSymbol;
  k.name = name;
  return Expr(Pool::Get().Intern(k));
}

Expr Expr::Rational(std::int64_t num, std::int64_t den) {
  if (den == 0) {
    throw std::invalid_argument(fmt::format("symbolic: Expr::Rational({}, 0): zero denominator", num));
  }
  return MakeConstant(Normalise(num, den));
}

Expr Expr::FromId(std::uint32_t id) {
  if (id >= Pool::Get().size()) {
    throw std::invalid_argument(fmt::format("symbolic: no node with id {}", id));
  }
  return Expr(Pool::Get().ById(id));
}

std::uint32_t NodeCount() { return Pool::Get().size(); }

double Expr::constant_value() const {
  if (!is_constant()) WrongKind("constant_value", *this);
  return node_->value;
}

long double Expr::constant_value_long() const {
  if (!is_constant()) WrongKind("constant_value_long", *this);
  if (node_->rational) return static_cast<long double>(node_->num) / static_cast<long double>(node_->den);
  return node_->value;
}

bool Expr::is_rational() const {
  if (!is_constant()) WrongKind("is_rational", *this);
  return node_->rational;
}

std::int64_t Expr::numerator() const {
  if (!is_constant() || !node_->rational) WrongKind("numerator", *this);
  return node_->num;
}

std::int64_t Expr::denominator() const {
  if (!is_constant() || !node_->rational) WrongKind("denominator", *this);
  return node_->den;
}

bool Expr::IsZero() const { return node_ == Pool::Get().zero(); }
bool Expr::IsOne() const { return node_ == Pool::Get().one(); }

std::string_view Expr::symbol_name() const {
  if (!is_symbol()) WrongKind("symbol_name", *this);
  return node_->name;
}

int Expr::exponent() const {
  if (kind() != Kind::kPow) WrongKind("exponent", *this);
  return node_->exponent;
}

std::string Expr::ToString() const {
  Printer printer;
  return printer.Print(*this).text;
}

// ---------------------------------------------------------------- operations

Expr operator+(Expr a, Expr b) {
  if (a.IsZero()) return b;
  if (b.IsZero()) return a;
  Expr args[2] = {a, b};
  return MakeAdd(args);
}

Expr operator-(Expr a, Expr b) { return a + Negate(b); }

Expr operator*(Expr a, Expr b) {
  if (a.IsOne()) return b;
  if (b.IsOne()) return a;
  Expr args[2] = {a, b};
  return MakeMul(args);
}

Expr operator/(Expr a, Expr b) { return a * MakePow(b, -1); }
Expr operator-(Expr a) { return Negate(a); }
Expr& operator+=(Expr& a, Expr b) { return a = a + b; }
Expr& operator-=(Expr& a, Expr b) { return a = a - b; }
Expr& operator*=(Expr& a, Expr b) { return a = a * b; }
Expr& operator/=(Expr& a, Expr b) { return a = a / b; }

Expr Sum(std::span<const Expr> terms) { return MakeAdd(terms); }
Expr Product(std::span<const Expr> factors) { return MakeMul(factors); }

Expr sin(Expr x) {
  if (x.is_constant()) return Expr(std::sin(x.constant_value()));
  if (HasNegativeCoefficient(x)) return Negate(sin(Negate(x)));
  return Unary(Kind::kSin, x);
}

Expr cos(Expr x) {
  if (x.is_constant()) return Expr(std::cos(x.constant_value()));
  if (HasNegativeCoefficient(x)) return cos(Negate(x));
  return Unary(Kind::kCos, x);
}

Expr sqrt(Expr x) {
  if (x.is_constant()) {
    Number n = NumberOf(x);
    if (n.rational) {
      std::int64_t rn = 0, rd = 0;
      if (ExactSqrt(n.num, &rn) && ExactSqrt(n.den, &rd)) return MakeConstant(ExactRational(rn, rd));
    } else if (n.value >= 0) {
      double r = std::sqrt(n.value);
      if (r * r == n.value) return Expr(r);
    }
  }
  return Unary(Kind::kSqrt, x);
}

Expr abs(Expr x) {
  if (x.is_constant()) return MakeConstant(AbsNumber(NumberOf(x)));
  if (x.kind() == Kind::kAbs) return x;
  if (HasCoefficient(x)) {
    Expr parts[2] = {MakeConstant(AbsNumber(NumberOf(x.args()[0]))), abs(TermBase(x))};
    return MakeMul(parts);
  }
  return Unary(Kind::kAbs, x);
}

Expr pow(Expr x, int n) { return MakePow(x, n); }
Expr square(Expr x) { return MakePow(x, 2); }

Expr less(Expr a, Expr b) {
  if (a.is_constant() && b.is_constant()) return Expr(LessNumbers(NumberOf(a), NumberOf(b)) ? 1 : 0);
  if (a == b) return Expr(0);
  Expr args[2] = {a, b};
  return InternOp(Kind::kLess, args);
}

Expr select(Expr cond, Expr a, Expr b) {
  if (cond.is_constant()) return cond.IsZero() ? b : a;
  if (a == b) return a;
  Expr args[3] = {cond, a, b};
  return InternOp(Kind::kSelect, args);
}

SplitCoefficient SplitCoeff(Expr x) {
  if (HasCoefficient(x)) return {x.args()[0], TermBase(x)};
  if (x.is_constant()) return {x, Expr(1)};
  return {Expr(1), x};
}

}  // namespace bipedgen::symbolic
