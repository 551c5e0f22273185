#include "derive/symbolic/expr.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "derive/symbolic/print.h"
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
  if (IsZeroNumber(a)) return b;  // operands are normalised already
  if (IsZeroNumber(b)) return a;
  if (a.rational && b.rational) {
    return Normalise(Int128{a.num} * b.den + Int128{b.num} * a.den, Int128{a.den} * b.den);
  }
  return FromDouble(a.value + b.value);
}

Number MulNumbers(const Number& a, const Number& b) {
  if (IsOneNumber(a)) return b;
  if (IsOneNumber(b)) return a;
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

// What follows a node's header: the arguments of an operation, or these.
struct ConstantPayload {
  std::int64_t num;  // rational constants
  std::int64_t den;
  double value;  // rounded value of num/den if rational
};
struct SymbolPayload {
  const char* name;
  std::size_t size;
};

const ConstantPayload& ConstantOf(const Node* n) {
  return *std::launder(reinterpret_cast<const ConstantPayload*>(n + 1));
}
std::string_view NameOf(const Node* n) {
  const auto& p = *std::launder(reinterpret_cast<const SymbolPayload*>(n + 1));
  return {p.name, p.size};
}

// Hash-consing pool. Each node is its 32-byte header followed by its
// arguments (or constant / symbol payload, the name's characters after it),
// bump-allocated in large chunks: nodes made together sit together, and no
// node costs a heap allocation of its own. Nothing is ever freed.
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
    std::size_t mask = table_size_ - 1;
    std::size_t slot = h & mask;
    while (const Node* n = table_[slot]) {
      if (n->hash == h && Matches(*n, key)) return n;
      slot = (slot + 1) & mask;
    }
    const Node* n = Create(key, h);
    table_[slot] = n;
    if (++count_ * 2 > table_size_) Rehash();
    return n;
  }

  std::uint32_t size() const { return static_cast<std::uint32_t>(by_id_.size()); }
  const Node* ById(std::uint32_t id) const { return by_id_.at(id); }

  const Node* zero() const { return zero_; }
  const Node* one() const { return one_; }

 private:
  Pool() {
    table_ = NewTable(table_size_);
    by_id_.reserve(1 << 12);
    Key z;
    z.kind = Kind::kConstant;
    z.rational = true;
    zero_ = Intern(z);
    z.num = 1;
    z.value = 1.0;
    one_ = Intern(z);
  }

  // One multiply per field, one finalising mix.
  static std::uint64_t HashKey(const Key& k) {
    constexpr std::uint64_t kMul = 0x9e3779b97f4a7c15ULL;
    std::uint64_t h = (0x51ed27f3a1c0ffeeULL ^ static_cast<std::uint64_t>(k.kind)) * kMul;
    auto add = [&h](std::uint64_t v) {
      h = (h ^ v) * kMul;
      h ^= h >> 32;
    };
    switch (k.kind) {
      case Kind::kConstant:
        if (k.rational) {
          add(static_cast<std::uint64_t>(k.num));
          add(static_cast<std::uint64_t>(k.den));
        } else {
          add(std::bit_cast<std::uint64_t>(k.value) ^ 0xd1b54a32d192ed03ULL);
        }
        break;
      case Kind::kSymbol:
        add(std::hash<std::string_view>{}(k.name));
        break;
      case Kind::kPow:
        add(static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.exponent)));
        break;
      default:
        break;
    }
    for (const Expr& a : k.args) add(a.id());
    return Mix(0, h);
  }

  static bool Matches(const Node& n, const Key& k) {
    if (n.kind != k.kind || n.num_args != k.args.size()) return false;
    switch (k.kind) {
      case Kind::kConstant: {
        if (n.rational != k.rational) return false;
        const ConstantPayload& c = ConstantOf(&n);
        if (k.rational) return c.num == k.num && c.den == k.den;
        return std::bit_cast<std::uint64_t>(c.value) == std::bit_cast<std::uint64_t>(k.value);
      }
      case Kind::kSymbol:
        return NameOf(&n) == k.name;
      case Kind::kPow:
        if (n.exponent != k.exponent) return false;
        break;
      default:
        break;
    }
    const Expr* args = std::launder(reinterpret_cast<const Expr*>(&n + 1));
    for (std::size_t i = 0; i < k.args.size(); ++i) {
      if (!(args[i] == k.args[i])) return false;
    }
    return true;
  }

  static constexpr std::size_t Round8(std::size_t n) { return (n + 7) & ~std::size_t{7}; }

  const Node* Create(const Key& k, std::uint64_t h) {
    if (by_id_.size() >= std::numeric_limits<std::uint32_t>::max()) {
      throw std::logic_error("symbolic: node pool exhausted (2^32 nodes)");
    }
    std::size_t bytes = sizeof(Node);
    if (k.kind == Kind::kConstant) {
      bytes += sizeof(ConstantPayload);
    } else if (k.kind == Kind::kSymbol) {
      bytes += sizeof(SymbolPayload) + Round8(k.name.size());
    } else {
      bytes += k.args.size() * sizeof(Expr);
    }
    std::byte* memory = Allocate(bytes);
    Node* n = ::new (static_cast<void*>(memory)) Node;
    n->kind = k.kind;
    n->rational = k.rational;
    n->reserved = 0;
    n->num_args = static_cast<std::uint32_t>(k.args.size());
    n->id = static_cast<std::uint32_t>(by_id_.size());
    n->exponent = k.exponent;
    n->hash = h;
    n->term_base = nullptr;
    std::byte* tail = memory + sizeof(Node);
    if (k.kind == Kind::kConstant) {
      ::new (static_cast<void*>(tail)) ConstantPayload{k.num, k.den, k.value};
    } else if (k.kind == Kind::kSymbol) {
      char* name = reinterpret_cast<char*>(tail + sizeof(SymbolPayload));
      std::memcpy(name, k.name.data(), k.name.size());
      ::new (static_cast<void*>(tail)) SymbolPayload{name, k.name.size()};
    } else {
      std::uninitialized_copy(k.args.begin(), k.args.end(), reinterpret_cast<Expr*>(tail));
    }
    by_id_.push_back(n);
    return n;
  }

  // 8-byte aligned, uninitialised (never zero-filled: pages are touched only
  // when nodes are written into them).
  std::byte* Allocate(std::size_t bytes) {
    if (bytes > arena_left_) {
      std::size_t chunk = std::max<std::size_t>(bytes, std::size_t{1} << 18);
      arena_.push_back(std::unique_ptr<std::byte[]>(new std::byte[chunk]));
      arena_next_ = arena_.back().get();
      arena_left_ = chunk;
    }
    std::byte* out = arena_next_;
    arena_next_ += bytes;
    arena_left_ -= bytes;
    return out;
  }

  // The table lives in zero pages (all slots null), touched as slots fill.
  static const Node** NewTable(std::size_t size) {
    return static_cast<const Node**>(detail::ZeroedAllocate(size * sizeof(const Node*)));
  }

  void Rehash() {
    std::size_t size = table_size_ * 2;
    const Node** table = NewTable(size);
    std::size_t mask = size - 1;
    for (std::size_t i = 0; i < table_size_; ++i) {
      const Node* n = table_[i];
      if (!n) continue;
      std::size_t slot = n->hash & mask;
      while (table[slot]) slot = (slot + 1) & mask;
      table[slot] = n;
    }
    detail::ZeroedFree(table_, table_size_ * sizeof(const Node*));
    table_ = table;
    table_size_ = size;
  }

  const Node** table_ = nullptr;
  std::size_t table_size_ = std::size_t{1} << 13;
  std::size_t count_ = 0;
  std::vector<const Node*> by_id_;
  std::vector<std::unique_ptr<std::byte[]>> arena_;
  std::byte* arena_next_ = nullptr;
  std::size_t arena_left_ = 0;
  const Node* zero_ = nullptr;
  const Node* one_ = nullptr;
};

Number NumberOf(const Node* n) {
  const ConstantPayload& c = ConstantOf(n);
  return Number{n->rational, c.num, c.den, c.value};
}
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
      n->term_base = e.args()[1].node();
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

// A running constant: reuses the node when it is the only constant seen.
struct ConstantSum {
  Number value;
  const Node* node = nullptr;  // the only constant operand, if exactly one
  int count = 0;
};

struct Term {
  const Node* base;
  const Node* coef;      // the coefficient's node; nullptr for 1
  const Node* original;  // reused when the term does not merge
};

Number CoefficientNumber(const Term& t) { return t.coef ? NumberOf(t.coef) : ExactRational(1, 1); }

// Sorts by key(x), fast when nearly sorted (the usual case: the terms of an
// existing sum plus a few new ones).
template <typename T, typename Key>
void SortNearly(T* begin, T* end, Key key) {
  std::size_t descents = 0;
  for (T* p = begin + (begin != end); p < end; ++p) descents += key(p[0]) < key(p[-1]);
  if (descents == 0) return;
  if (descents > 4) {
    std::sort(begin, end, [&](const T& a, const T& b) { return key(a) < key(b); });
    return;
  }
  for (T* p = begin + 1; p < end; ++p) {  // insertion sort: a few elements out of place
    T x = *p;
    T* q = p;
    for (; q > begin && key(x) < key(q[-1]); --q) *q = q[-1];
    *q = x;
  }
}

// The sum of the coefficients of like terms (all sharing one base). Exact for
// rationals in any order; doubles are summed in increasing order, so the
// result does not depend on the order the terms came in.
Number SumCoefficients(const Term* begin, const Term* end) {
  bool exact = true;
  for (const Term* t = begin; t != end && exact; ++t) exact = !t->coef || t->coef->rational;
  if (exact || end - begin < 3) {
    Number sum = CoefficientNumber(*begin);
    for (const Term* t = begin + 1; t != end; ++t) sum = AddNumbers(sum, CoefficientNumber(*t));
    return sum;
  }
  SmallVec<double, 8> values;
  for (const Term* t = begin; t != end; ++t) values.push_back(CoefficientNumber(*t).value);
  std::sort(values.begin(), values.end());
  Number sum = FromDouble(values[0]);
  for (std::size_t i = 1; i < values.size(); ++i) sum = AddNumbers(sum, FromDouble(values[i]));
  return sum;
}

Expr MakeAdd(std::span<const Expr> in) {
  ConstantSum constant{ExactRational(0, 1)};
  std::size_t total = 0;
  for (const Expr& x : in) total += x.kind() == Kind::kAdd ? x.args().size() : 1;
  SmallVec<Term, 8> terms;
  terms.reserve(total);
  auto push = [&](Expr x) {
    if (x.is_constant()) {
      constant.value = constant.count++ == 0 ? NumberOf(x) : AddNumbers(constant.value, NumberOf(x));
      constant.node = constant.count == 1 ? x.node() : nullptr;
    } else if (HasCoefficient(x)) {
      terms.push_back({TermBase(x).node(), x.args()[0].node(), x.node()});
    } else {
      terms.push_back({x.node(), nullptr, x.node()});
    }
  };
  for (const Expr& x : in) {
    if (x.kind() == Kind::kAdd) {
      for (const Expr& a : x.args()) push(a);
    } else {
      push(x);
    }
  }
  SortNearly(terms.begin(), terms.end(), [](const Term& t) { return t.base->id; });
  // out[0] is kept for the constant term.
  SmallVec<Expr, 8> out;
  out.reserve(terms.size() + 1);
  out.push_back(Expr());
  for (std::size_t i = 0; i < terms.size();) {
    std::size_t j = i + 1;
    while (j < terms.size() && terms[j].base == terms[i].base) ++j;
    if (j == i + 1) {
      out.push_back(Wrap(terms[i].original));
    } else {
      Number coef = SumCoefficients(&terms[i], &terms[0] + j);
      if (!IsZeroNumber(coef)) out.push_back(Scale(coef, Wrap(terms[i].base)));
    }
    i = j;
  }
  auto constant_expr = [&] { return constant.node ? Wrap(constant.node) : MakeConstant(constant.value); };
  if (out.size() == 1) return constant_expr();
  if (out.size() == 2 && IsZeroNumber(constant.value)) return out[1];
  SortNearly(out.begin() + 1, out.end(), [](const Expr& e) { return e.id(); });
  std::span<const Expr> args = out.span();
  if (IsZeroNumber(constant.value)) {
    args = args.subspan(1);
  } else {
    out[0] = constant_expr();
  }
  return InternOp(Kind::kAdd, args);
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
  ConstantSum product{ExactRational(1, 1)};  // the coefficient
  Number& coef = product.value;
  SmallVec<Factor, 8> factors;
  auto push = [&](Expr x) {
    if (x.is_constant()) {
      coef = product.count++ == 0 ? NumberOf(x) : MulNumbers(coef, NumberOf(x));
      product.node = product.count == 1 ? x.node() : nullptr;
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
  auto coef_expr = [&] { return product.node ? Wrap(product.node) : MakeConstant(coef); };
  if (IsZeroNumber(coef)) return coef_expr();
  SortNearly(factors.begin(), factors.end(), [](const Factor& f) { return f.base->id; });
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
    redo.push_back(coef_expr());
    return MakeMul(redo.span());
  }
  if (out.empty()) return coef_expr();
  if (out.size() == 1 && IsOneNumber(coef)) return out[0];
  SortNearly(out.begin(), out.end(), [](const Expr& e) { return e.id(); });
  if (IsOneNumber(coef)) return InternOp(Kind::kMul, out.span());
  SmallVec<Expr, 8> args;
  args.reserve(out.size() + 1);
  args.push_back(coef_expr());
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

// The text of a node is its printed form P, cut to kMaxPrinted characters
// plus "..." when longer. Texts are not materialised: each node's P is a list
// of segments (literals and references to the children's texts), so printing
// a DAG costs O(nodes + edges) whatever the lengths, and only the root's text
// (at most kMaxPrinted + 3 characters) is ever copied out. Operands are
// sorted by comparing these ropes lazily, chunk by chunk.

constexpr int kPrecSum = 1;
constexpr int kPrecProduct = 2;
constexpr int kPrecPower = 3;
constexpr int kPrecAtom = 4;
constexpr std::uint32_t kMaxPrinted = 8192;  // per node: bounds memory on shared DAGs
constexpr char kDots[] = "...";
constexpr std::uint64_t kFlat = 256;  // texts up to this long are stored flat

std::string ShortestDouble(double v) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

}  // namespace

namespace detail {

class TextPrinter::Impl {
 public:
  std::string Text(Expr root) {
    PostOrder(
        std::span<const Expr>(&root, 1),
        [&](Expr e) {
          if (!index_.contains(e)) Print(e);
        },
        [&](Expr e) { return !index_.contains(e); });
    const Entry& r = entries_[index_.at(root)];
    std::string out;
    out.reserve(r.length);
    Cursor c(*this);
    c.Start(segments_.data() + r.begin, r.count, r.capped ? kMaxPrinted : r.length);
    for (std::string_view chunk = c.Next(); !chunk.empty(); chunk = c.Next()) out.append(chunk);
    if (r.capped) out += "...";
    return out;
  }

 private:
  struct Segment {
    const char* text;      // nullptr: the text of entry `node`
    std::uint32_t length;  // characters
    std::uint32_t node;
  };
  struct Entry {
    std::uint32_t begin = 0;   // segments_[begin, begin + count) is P
    std::uint32_t count = 0;
    std::uint32_t length = 0;  // length of the text (with the cut and "...")
    bool capped = false;
    bool flat = false;  // P is one literal (short texts)
    std::uint8_t prec = kPrecAtom;
  };
  // A range of a segment vector: one operand while sorting.
  struct Part {
    std::uint32_t begin;
    std::uint32_t end;
    bool negative;
  };

  // Characters of a rope, in chunks.
  class Cursor {
   public:
    explicit Cursor(const Impl& p) : p_(p) {}
    void Start(const Segment* segs, std::uint32_t count, std::uint32_t budget) {
      stack_.clear();
      produced_ = 0;
      Push(segs, count, budget);
    }
    // The next chunk; empty at the end.
    std::string_view Next() {
      while (!stack_.empty()) {
        Frame& f = stack_.back();
        if (f.budget == 0 || f.seg == f.end) {
          stack_.pop_back();
          continue;
        }
        const Segment& s = *f.seg;
        if (s.text) {
          std::uint32_t n = std::min(s.length - f.off, f.budget);
          const char* out = s.text + f.off;
          f.off += n;
          f.budget -= n;
          if (f.off == s.length) {
            ++f.seg;
            f.off = 0;
          }
          produced_ += n;
          return {out, n};
        }
        const Entry& child = p_.entries_[s.node];
        if (f.off == 0) {  // descend into the child's P, cut to what it prints
          std::uint32_t budget = std::min(f.budget, child.capped ? kMaxPrinted : child.length);
          f.budget -= budget;
          f.off = 1;
          Push(p_.segments_.data() + child.begin, child.count, budget);  // f is invalid from here
          continue;
        }
        if (child.capped && f.off < 4) {  // back from the child: its "...", off - 1 dots done
          std::uint32_t n = std::min<std::uint32_t>(4 - f.off, f.budget);
          const char* out = kDots + (f.off - 1);
          f.off += n;
          f.budget -= n;
          if (f.off == 4) {
            ++f.seg;
            f.off = 0;
          }
          produced_ += n;
          return {out, n};
        }
        ++f.seg;
        f.off = 0;
      }
      return {};
    }
    // At the start of a reference (with no chunk pending): the node and the
    // budget its text would get.
    bool AtReference(std::uint32_t* node, std::uint32_t* budget) {
      while (!stack_.empty() && (stack_.back().budget == 0 || stack_.back().seg == stack_.back().end)) {
        stack_.pop_back();
      }
      if (stack_.empty()) return false;
      const Frame& f = stack_.back();
      if (f.seg->text || f.off != 0) return false;
      const Entry& child = p_.entries_[f.seg->node];
      *node = f.seg->node;
      *budget = std::min(f.budget, child.capped ? kMaxPrinted : child.length);
      return true;
    }
    // After AtReference: passes over the reference's text (budget characters).
    void Skip(std::uint32_t budget) {
      Frame& f = stack_.back();
      f.budget -= budget;
      f.off = 1;
      produced_ += budget;
    }
    // After AtReference: enters the reference; returns the new frame's serial.
    std::uint64_t Descend(std::uint32_t budget) {
      Frame& f = stack_.back();
      const Entry& child = p_.entries_[f.seg->node];
      f.budget -= budget;
      f.off = 1;
      Push(p_.segments_.data() + child.begin, child.count, budget);
      return stack_.back().serial;
    }
    std::size_t depth() const { return stack_.size(); }
    // Whether the frame entered at `depth` with `serial` is still open.
    bool Open(std::size_t depth, std::uint64_t serial) const {
      return depth <= stack_.size() && stack_[depth - 1].serial == serial;
    }
    std::uint64_t produced() const { return produced_; }

   private:
    struct Frame {
      const Segment* seg;
      const Segment* end;
      std::uint32_t off;     // literal: characters done; reference: 0 before, 1.. after the child
      std::uint32_t budget;  // characters this frame may still produce
      std::uint64_t serial;
    };
    void Push(const Segment* begin, std::uint32_t count, std::uint32_t budget) {
      stack_.push_back({begin, begin + count, 0, budget, ++serial_});
    }
    const Impl& p_;
    std::vector<Frame> stack_;
    std::uint64_t produced_ = 0;  // characters returned since Start
    std::uint64_t serial_ = 0;
  };

  // Remembered comparisons of two nodes' texts: they first differ at offset
  // lcp, and sign is the comparison there. Keyed by (smaller, larger) index.
  struct Memo {
    std::uint64_t key = ~std::uint64_t{0};
    std::uint32_t lcp = 0;
    int sign = 0;
  };
  static std::uint64_t MemoKey(std::uint32_t a, std::uint32_t b) {
    return a < b ? (std::uint64_t{a} << 32 | b) : (std::uint64_t{b} << 32 | a);
  }
  const Memo* FindMemo(std::uint64_t key) const {
    if (memo_.empty()) return nullptr;
    std::size_t mask = memo_.size() - 1;
    for (std::size_t slot = Mix(0, key) & mask;; slot = (slot + 1) & mask) {
      if (memo_[slot].key == key) return &memo_[slot];
      if (memo_[slot].key == ~std::uint64_t{0}) return nullptr;
    }
  }
  void AddMemo(std::uint32_t a, std::uint32_t b, std::uint32_t lcp, int sign) {
    if (2 * (memo_count_ + 1) > memo_.size()) {
      std::vector<Memo> old = std::move(memo_);
      memo_.assign(std::max<std::size_t>(1024, 2 * old.size()), Memo{});
      memo_count_ = 0;
      for (const Memo& m : old) {
        if (m.key != ~std::uint64_t{0}) Insert(m);
      }
    }
    Insert({MemoKey(a, b), lcp, a < b ? sign : -sign});
  }
  void Insert(const Memo& m) {
    std::size_t mask = memo_.size() - 1;
    for (std::size_t slot = Mix(0, m.key) & mask;; slot = (slot + 1) & mask) {
      if (memo_[slot].key == m.key) return;
      if (memo_[slot].key == ~std::uint64_t{0}) {
        memo_[slot] = m;
        ++memo_count_;
        return;
      }
    }
  }

  // Three-way comparison of two ropes as strings (memcmp order, then length).
  // Where both sides reach a reference at the same offset, the same node is
  // skipped whole, and two different nodes are compared once: the outcome is
  // remembered, so shared deep prefixes are not walked again and again.
  int Compare(const Segment* a, std::uint32_t na, const Segment* b, std::uint32_t nb) {
    if (na > 0 && nb > 0 && a[0].text && b[0].text) {  // most texts differ in their first literal
      std::size_t n = std::min(a[0].length, b[0].length);
      if (int r = std::memcmp(a[0].text, b[0].text, n); r != 0) return r < 0 ? -1 : 1;
    }
    Cursor& ca_cursor = cursor_a_;
    Cursor& cb_cursor = cursor_b_;
    ca_cursor.Start(a, na, std::numeric_limits<std::uint32_t>::max());
    cb_cursor.Start(b, nb, std::numeric_limits<std::uint32_t>::max());
    pairs_.clear();
    // Records, for every pair of texts entered together and still open, that
    // they first differ at offset `at` (from the start of the comparison).
    auto finish = [&](int sign, std::uint64_t at) {
      for (const Pair& p : pairs_) {
        if (ca_cursor.Open(p.depth_a, p.serial_a) && cb_cursor.Open(p.depth_b, p.serial_b)) {
          AddMemo(p.node_a, p.node_b, static_cast<std::uint32_t>(at - p.start), sign);
        }
      }
      return sign;
    };
    std::string_view ca, cb;
    while (true) {
      if (ca.empty() && cb.empty()) {
        std::uint32_t node_a = 0, node_b = 0, budget_a = 0, budget_b = 0;
        while (ca_cursor.AtReference(&node_a, &budget_a) && cb_cursor.AtReference(&node_b, &budget_b)) {
          if (node_a == node_b && budget_a == budget_b) {  // the same text on both sides
            ca_cursor.Skip(budget_a);
            cb_cursor.Skip(budget_b);
            continue;
          }
          if (node_a != node_b) {
            if (const Memo* m = FindMemo(MemoKey(node_a, node_b)); m && m->lcp < budget_a && m->lcp < budget_b) {
              int sign = node_a < node_b ? m->sign : -m->sign;
              return finish(sign, ca_cursor.produced() + m->lcp);
            }
          }
          Pair pair{node_a, node_b, 0, 0, 0, 0, ca_cursor.produced()};
          pair.serial_a = ca_cursor.Descend(budget_a);
          pair.serial_b = cb_cursor.Descend(budget_b);
          pair.depth_a = ca_cursor.depth();
          pair.depth_b = cb_cursor.depth();
          if (node_a != node_b) pairs_.push_back(pair);
        }
      }
      if (ca.empty()) ca = ca_cursor.Next();
      if (cb.empty()) cb = cb_cursor.Next();
      if (ca.empty() || cb.empty()) return static_cast<int>(!ca.empty()) - static_cast<int>(!cb.empty());
      std::size_t n = std::min(ca.size(), cb.size());
      if (int r = std::memcmp(ca.data(), cb.data(), n); r != 0) {
        std::size_t i = 0;
        while (ca[i] == cb[i]) ++i;
        std::uint64_t at = ca_cursor.produced() - ca.size() + i;
        return finish(r < 0 ? -1 : 1, at);
      }
      ca.remove_prefix(n);
      cb.remove_prefix(n);
    }
  }

  // Sorts parts (ranges of segs) by text, then positive before negative.
  void SortParts(std::vector<Segment>& segs, Part* begin, Part* end) {
    if (end - begin < 2) return;
    std::sort(begin, end, [&](const Part& x, const Part& y) {
      int r = Compare(segs.data() + x.begin, x.end - x.begin, segs.data() + y.begin, y.end - y.begin);
      if (r != 0) return r < 0;
      return x.negative < y.negative;
    });
  }

  char* Reserve(std::size_t n) {
    if (n > arena_left_) {
      std::size_t chunk = std::max<std::size_t>(n, 16384);
      arena_.push_back(std::unique_ptr<char[]>(new char[chunk]));
      arena_next_ = arena_.back().get();
      arena_left_ = chunk;
    }
    char* out = arena_next_;
    arena_next_ += n;
    arena_left_ -= n;
    return out;
  }
  const char* Store(std::string_view s) {
    char* out = Reserve(s.size());
    std::memcpy(out, s.data(), s.size());
    return out;
  }
  static Segment Lit(const char* text, std::size_t n) { return {text, static_cast<std::uint32_t>(n), 0}; }
  static Segment Lit(std::string_view s) { return Lit(s.data(), s.size()); }
  Segment Owned(std::string_view s) { return Lit(Store(s), s.size()); }
  Segment Integer(std::int64_t v) {
    char buf[24];
    auto res = std::to_chars(buf, buf + sizeof(buf), v);
    return Owned(std::string_view(buf, static_cast<std::size_t>(res.ptr - buf)));
  }
  // The text of e: its flat literal when short, else a reference.
  Segment Ref(Expr e) const {
    std::uint32_t i = index_.at(e);
    const Entry& entry = entries_[i];
    if (entry.flat) return segments_[entry.begin];
    return {nullptr, entry.length, i};
  }
  // Paren(Of(e), min_prec)
  void Paren(std::vector<Segment>& out, Expr e, int min_prec) const {
    if (entries_[index_.at(e)].prec >= min_prec) {
      out.push_back(Ref(e));
    } else {
      out.push_back(Lit("("));
      out.push_back(Ref(e));
      out.push_back(Lit(")"));
    }
  }
  // Constant text and precedence.
  std::pair<Segment, int> ConstantText(const Number& n) {
    if (n.rational) {
      if (n.den == 1) return {Integer(n.num), n.num < 0 ? kPrecSum : kPrecAtom};
      char num[24], den[24];
      auto rn = std::to_chars(num, num + sizeof(num), n.num);
      auto rd = std::to_chars(den, den + sizeof(den), n.den);
      std::string text(num, rn.ptr);
      text += '/';
      text.append(den, rd.ptr);
      return {Owned(text), n.num < 0 ? kPrecSum : kPrecProduct};
    }
    return {Owned(ShortestDouble(n.value)), n.value < 0 ? kPrecSum : kPrecAtom};
  }

  void AppendJoined(std::vector<Segment>& out, const std::vector<Segment>& segs, const Part* begin, const Part* end) {
    for (const Part* p = begin; p != end; ++p) {
      if (p != begin) out.push_back(Lit("*"));
      out.insert(out.end(), segs.begin() + p->begin, segs.begin() + p->end);
    }
  }

  // |coef| * factors as "a*b/(c*d)" into out. coef must be non-negative.
  void Product(std::vector<Segment>& out, const Number& coef, std::span<const Expr> factors) {
    prod_segs_.clear();
    num_.clear();
    den_.clear();
    for (const Expr& f : factors) {
      auto begin = static_cast<std::uint32_t>(prod_segs_.size());
      if (f.kind() == Kind::kPow && f.exponent() < 0) {
        Paren(prod_segs_, f.args()[0], kPrecAtom);
        if (f.exponent() != -1) {
          prod_segs_.push_back(Lit("^"));
          prod_segs_.push_back(Integer(-std::int64_t{f.exponent()}));
        }
        den_.push_back({begin, static_cast<std::uint32_t>(prod_segs_.size()), false});
      } else {
        Paren(prod_segs_, f, kPrecProduct);
        num_.push_back({begin, static_cast<std::uint32_t>(prod_segs_.size()), false});
      }
    }
    SortParts(prod_segs_, num_.data(), num_.data() + num_.size());
    SortParts(prod_segs_, den_.data(), den_.data() + den_.size());
    bool has_coef_num = false, has_coef_den = false;
    Segment coef_num{}, coef_den{};
    if (coef.rational) {
      if (coef.num != 1) {
        coef_num = Integer(coef.num);
        has_coef_num = true;
      }
      if (coef.den != 1) {
        coef_den = Integer(coef.den);
        has_coef_den = true;
      }
    } else {
      coef_num = Owned(ShortestDouble(coef.value));
      has_coef_num = true;
    }
    if (has_coef_num) {
      out.push_back(coef_num);
      if (!num_.empty()) out.push_back(Lit("*"));
    } else if (num_.empty()) {
      out.push_back(Lit("1"));
    }
    AppendJoined(out, prod_segs_, num_.data(), num_.data() + num_.size());
    if (!has_coef_den && den_.empty()) return;
    out.push_back(Lit("/"));
    bool single = den_.size() + (has_coef_den ? 1 : 0) == 1;
    if (!single) out.push_back(Lit("("));
    if (has_coef_den) {
      out.push_back(coef_den);
      if (!den_.empty()) out.push_back(Lit("*"));
    }
    AppendJoined(out, prod_segs_, den_.data(), den_.data() + den_.size());
    if (!single) out.push_back(Lit(")"));
  }

  void Print(Expr e) {
    Entry entry;
    entry.begin = static_cast<std::uint32_t>(segments_.size());
    entry.prec = PrintNode(e, segments_);
    entry.count = static_cast<std::uint32_t>(segments_.size()) - entry.begin;
    std::uint64_t length = 0;
    for (std::uint32_t i = entry.begin; i < entry.begin + entry.count; ++i) length += segments_[i].length;
    entry.capped = length > kMaxPrinted;
    entry.length = entry.capped ? kMaxPrinted + 3 : static_cast<std::uint32_t>(length);
    if (length <= kFlat && entry.count > 1) {
      // Short: its children are short too, so every segment is a literal;
      // store the text as one.
      char* text = Reserve(length);
      std::size_t at = 0;
      for (std::uint32_t i = entry.begin; i < entry.begin + entry.count; ++i) {
        std::memcpy(text + at, segments_[i].text, segments_[i].length);
        at += segments_[i].length;
      }
      segments_.resize(entry.begin);
      segments_.push_back(Lit(text, length));
      entry.count = 1;
    }
    entry.flat = !entry.capped && entry.count == 1 && segments_[entry.begin].text;
    index_.set(e, static_cast<std::uint32_t>(entries_.size()));
    entries_.push_back(entry);
  }

  // Appends P(e) to out; returns its precedence.
  int PrintNode(Expr e, std::vector<Segment>& out) {
    auto args = e.args();
    switch (e.kind()) {
      case Kind::kConstant: {
        auto [text, prec] = ConstantText(NumberOf(e));
        out.push_back(text);
        return prec;
      }
      case Kind::kSymbol:
        out.push_back(Lit(e.symbol_name()));
        return kPrecAtom;
      case Kind::kAdd: {
        add_segs_.clear();
        terms_.clear();
        bool has_constant = false, constant_negative = false;
        Segment constant{};
        for (const Expr& a : args) {
          if (a.is_constant()) {
            Number c = NumberOf(a);
            constant_negative = IsNegative(c);
            constant = ConstantText(AbsNumber(c)).first;
            has_constant = true;
          } else if (HasNegativeCoefficient(a)) {
            auto begin = static_cast<std::uint32_t>(add_segs_.size());
            Product(add_segs_, AbsNumber(NumberOf(a.args()[0])), a.args().subspan(1));
            terms_.push_back({begin, static_cast<std::uint32_t>(add_segs_.size()), true});
          } else {
            auto begin = static_cast<std::uint32_t>(add_segs_.size());
            add_segs_.push_back(Ref(a));
            terms_.push_back({begin, begin + 1, false});
          }
        }
        SortParts(add_segs_, terms_.data(), terms_.data() + terms_.size());
        if (has_constant) {
          auto begin = static_cast<std::uint32_t>(add_segs_.size());
          add_segs_.push_back(constant);
          terms_.push_back({begin, begin + 1, constant_negative});
        }
        for (std::size_t i = 0; i < terms_.size(); ++i) {
          if (i == 0) {
            if (terms_[i].negative) out.push_back(Lit("-"));
          } else {
            out.push_back(Lit(terms_[i].negative ? " - " : " + "));
          }
          out.insert(out.end(), add_segs_.begin() + terms_[i].begin, add_segs_.begin() + terms_[i].end);
        }
        return kPrecSum;
      }
      case Kind::kMul: {
        Number coef = HasCoefficient(e) ? NumberOf(args[0]) : ExactRational(1, 1);
        auto factors = HasCoefficient(e) ? args.subspan(1) : args;
        bool negative = IsNegative(coef);
        if (negative) out.push_back(Lit("-"));
        Product(out, AbsNumber(coef), factors);
        return negative ? kPrecSum : kPrecProduct;
      }
      case Kind::kPow: {
        int n = e.exponent();
        if (n < 0) out.push_back(Lit("1/"));
        Paren(out, args[0], kPrecAtom);
        if (n > 0) {
          out.push_back(Lit("^"));
          out.push_back(Integer(n));
          return kPrecPower;
        }
        if (n != -1) {
          out.push_back(Lit("^"));
          out.push_back(Integer(-std::int64_t{n}));
        }
        return kPrecProduct;
      }
      case Kind::kSin:
      case Kind::kCos:
      case Kind::kSqrt:
      case Kind::kAbs: {
        const char* name = e.kind() == Kind::kSin ? "sin(" : e.kind() == Kind::kCos ? "cos(" : e.kind() == Kind::kSqrt ? "sqrt(" : "abs(";
        out.push_back(Lit(std::string_view(name)));
        out.push_back(Ref(args[0]));
        out.push_back(Lit(")"));
        return kPrecAtom;
      }
      case Kind::kLess:
        out.push_back(Lit("("));
        out.push_back(Ref(args[0]));
        out.push_back(Lit(" < "));
        out.push_back(Ref(args[1]));
        out.push_back(Lit(")"));
        return kPrecAtom;
      case Kind::kSelect:
        out.push_back(Lit("select("));
        out.push_back(Ref(args[0]));
        out.push_back(Lit(", "));
        out.push_back(Ref(args[1]));
        out.push_back(Lit(", "));
        out.push_back(Ref(args[2]));
        out.push_back(Lit(")"));
        return kPrecAtom;
    }
    throw std::logic_error("symbolic: unknown node kind");
  }

  NodeMap<std::uint32_t> index_;  // node -> entries_ index
  std::vector<Entry> entries_;
  std::vector<Segment> segments_;
  std::vector<Segment> add_segs_, prod_segs_;  // operands being sorted
  std::vector<Part> terms_, num_, den_;
  Cursor cursor_a_{*this}, cursor_b_{*this};
  struct Pair {  // texts entered together in a comparison
    std::uint32_t node_a, node_b;
    std::size_t depth_a, depth_b;
    std::uint64_t serial_a, serial_b;
    std::uint64_t start;  // offset where both began
  };
  std::vector<Pair> pairs_;
  std::vector<Memo> memo_;
  std::size_t memo_count_ = 0;
  std::vector<std::unique_ptr<char[]>> arena_;  // numbers' text
  char* arena_next_ = nullptr;
  std::size_t arena_left_ = 0;
};

TextPrinter::TextPrinter() : impl_(std::make_unique<Impl>()) {}
TextPrinter::~TextPrinter() = default;
std::string TextPrinter::Text(Expr e) { return impl_->Text(e); }

}  // namespace detail

namespace {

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
  return ConstantOf(node_).value;
}

long double Expr::constant_value_long() const {
  if (!is_constant()) WrongKind("constant_value_long", *this);
  const ConstantPayload& c = ConstantOf(node_);
  if (node_->rational) return static_cast<long double>(c.num) / static_cast<long double>(c.den);
  return c.value;
}

bool Expr::is_rational() const {
  if (!is_constant()) WrongKind("is_rational", *this);
  return node_->rational;
}

std::int64_t Expr::numerator() const {
  if (!is_constant() || !node_->rational) WrongKind("numerator", *this);
  return ConstantOf(node_).num;
}

std::int64_t Expr::denominator() const {
  if (!is_constant() || !node_->rational) WrongKind("denominator", *this);
  return ConstantOf(node_).den;
}

bool Expr::IsZero() const { return node_ == Pool::Get().zero(); }
bool Expr::IsOne() const { return node_ == Pool::Get().one(); }

std::string_view Expr::symbol_name() const {
  if (!is_symbol()) WrongKind("symbol_name", *this);
  return NameOf(node_);
}

int Expr::exponent() const {
  if (kind() != Kind::kPow) WrongKind("exponent", *this);
  return node_->exponent;
}

std::string Expr::ToString() const {
  detail::TextPrinter printer;
  return printer.Text(*this);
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
