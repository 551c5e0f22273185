#include <bipedgen/derive/symbolic/expr.h>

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

#include <bipedgen/derive/symbolic/expr_internal.h>
#include <bipedgen/derive/symbolic/node_pool.h>
#include <bipedgen/derive/symbolic/number.h>
#include <bipedgen/derive/symbolic/print.h>
#include <bipedgen/derive/symbolic/small_vec.h>
#include <bipedgen/derive/symbolic/traversal.h>

namespace bipedgen::symbolic {

using detail::ConstantOf;
using detail::ConstantPayload;
using detail::CurrentPool;
using detail::NameOf;
using detail::Node;
using detail::NodePool;
using detail::SmallVec;
using namespace internal;  // NOLINT(google-build-using-namespace)


class ExprFactory {
 public:
  static Expr Wrap(const Node* n) { return Expr(n); }
};

namespace {

Expr Wrap(const Node* n) { return ExprFactory::Wrap(n); }

Expr MakeConstant(const Number& v) {
  NodePool::Key k;
  k.kind = Kind::kConstant;
  k.rational = v.rational;
  k.num = v.rational ? v.num : 0;
  k.den = v.rational ? v.den : 1;
  k.value = v.value;
  return Wrap(CurrentPool().Intern(k));
}

Expr InternOp(Kind kind, std::span<const Expr> args, std::int32_t exponent = 0) {
  NodePool::Key k;
  k.kind = kind;
  k.exponent = exponent;
  k.args = args;
  return Wrap(CurrentPool().Intern(k));
}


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


}  // namespace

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

Expr::Expr() : node_(CurrentPool().zero()) {}
Expr::Expr(double v) : node_(MakeConstant(FromDouble(v)).node_) {}
Expr::Expr(int v) : node_(v == 0 ? CurrentPool().zero() : v == 1 ? CurrentPool().one()
                                                               : MakeConstant(ExactRational(v, 1)).node_) {}

Expr Expr::Symbol(std::string_view name) {
  if (name.empty()) throw std::invalid_argument("symbolic: Expr::Symbol needs a non-empty name");
  NodePool::Key k;
  k.kind = Kind::kSymbol;
  k.name = name;
  return Expr(CurrentPool().Intern(k));
}

Expr Expr::Rational(std::int64_t num, std::int64_t den) {
  if (den == 0) {
    throw std::invalid_argument(fmt::format("symbolic: Expr::Rational({}, 0): zero denominator", num));
  }
  return MakeConstant(Normalise(num, den));
}

Expr Expr::FromId(std::uint32_t id) {
  if (id >= CurrentPool().size()) {
    throw std::invalid_argument(fmt::format("symbolic: no node with id {}", id));
  }
  return Expr(CurrentPool().ById(id));
}

std::uint32_t NodeCount() { return CurrentPool().size(); }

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

namespace internal {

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

Number NumberOf(const Node* n) {
  const ConstantPayload& c = ConstantOf(n);
  return Number{n->rational, c.num, c.den, c.value};
}
Number NumberOf(Expr e) { return NumberOf(e.node()); }

bool HasCoefficient(Expr e) { return e.kind() == Kind::kMul && e.args()[0].is_constant(); }

bool HasNegativeCoefficient(Expr x) {
  return HasCoefficient(x) && IsNegative(NumberOf(x.args()[0]));
}

}  // namespace internal

}  // namespace bipedgen::symbolic
