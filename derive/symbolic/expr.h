// Symbolic expressions: a cheap value type over immutable, interned nodes.
//
// Every Expr is one pointer to a node of a Graph (derive/symbolic/graph.h):
// the current graph of the thread that built it, which owns it and frees it
// when destroyed. Nodes are hash-consed within their graph: building the same
// structure twice yields the same node, so operator== is pointer identity and
// equals structural equality of canonical forms. Ids are given in creation
// order within a graph and never reused. A graph is used by one thread at a
// time; two threads with their own graphs build independently.
//
// Errors: bad caller input (an empty symbol name, a non-finite constant, a
// division by the constant zero, an unbound symbol, mismatched sizes) throws
// std::invalid_argument; broken internal invariants throw std::logic_error.
//
// Canonical forms (checked by the constructors, relied on by every pass):
//   Constant  exact rational num/den (den > 0, gcd 1, int64) for integers and
//             for a double that is the nearest double of some p/q with
//             q <= 10^6 (so 0.5 is 1/2, 0.1 is 1/10 and 0.0925 is 37/400);
//             any other double stays an IEEE double. A rational result whose
//             denominator is a power of two above 10^6 is stored as the double
//             it equals, so no value has two nodes. -0.0 is 0. Rational
//             arithmetic stays exact while it fits in int64, then falls back to
//             double.
//   Add       n-ary, >= 2 args: the constant term first when non-zero, then the
//             terms by increasing id. A term is never a constant or an Add; a
//             term c*m is a Mul whose first arg is its coefficient. No two terms
//             share the same non-constant part.
//   Mul       n-ary, >= 2 args: the coefficient first when != 1, then factors by
//             increasing id. A factor is never a constant or a Mul; x^n is Pow.
//             No two factors share a base. A Mul with coefficient has >= 1 factor.
//   Pow       base^n with integer n not in {0, 1}; the base is never a constant,
//             Mul or Pow. Division a/b is a * b^-1.
//   Sub, Neg  a - b is a + (-1)*b; -x is (-1)*x (a Mul with coefficient -1).
//   Less      less(a, b) is 1 if a < b else 0.  Select(c, a, b) is c != 0 ? a : b.
//
// Local rules applied at construction (each has a test in tests/symbolic):
//   R1  constant folding of every operation on constants (sin, cos, abs, pow,
//       less, +, -, *, /), exact for rationals; sqrt of a constant only when
//       the result is exact (sqrt(9/4) = 3/2, sqrt(2) stays symbolic)
//   R2  x + 0 -> x          R3  x * 1 -> x          R4  x * 0 -> 0
//   R5  x - x -> 0 and like terms: c1*m + c2*m -> (c1+c2)*m among the direct
//       terms of one sum (nested sums are flattened first)
//   R6  -(-x) -> x          (follows from coefficient folding)
//   R7  x * x -> x^2, x^a * x^b -> x^(a+b) for integer powers (x * x^-1 -> 1)
//   R8  pow(x, 0) -> 1 (also for x = 0), pow(x, 1) -> x, pow(x^a, b) -> x^(a*b),
//       pow(x*y, n) -> x^n * y^n, pow(sqrt(x), 2k) -> x^k
//   R9  sin(0) = 0, cos(0) = 1, sin(-m) = -sin(m), cos(-m) = cos(m), where -m
//       is a Mul with negative coefficient
//   R10 abs(abs(x)) = abs(x), abs(c*m) = |c|*abs(m)
//   R11 less(x, x) = 0; select with a constant condition folded;
//       select(c, a, a) -> a
//   R12 flattening: (a+b)+c is one Add, (a*b)*c is one Mul
// Nothing else is simplified: no expansion, no distribution of a constant over
// a sum, no trigonometric identities (use TestZero for those).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <new>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <bipedgen/derive/symbolic/graph.h>

namespace bipedgen::symbolic {

enum class Kind : std::uint8_t {
  kConstant,
  kSymbol,
  kAdd,
  kMul,
  kPow,  // integer exponent
  kSin,
  kCos,
  kSqrt,
  kAbs,
  kLess,    // a < b -> 1 or 0
  kSelect,  // cond != 0 ? a : b
};

// "Constant", "Symbol", "Add", ...
std::string_view KindName(Kind kind);

class Expr;

namespace detail {
// An interned node: this 32-byte header, immediately followed by its
// num_args arguments (an operation) or by its payload (a constant's value, a
// symbol's name). Immutable after creation except the cached term_base.
struct Node {
  enum Flags : std::uint16_t { kZero = 1, kOne = 2 };  // the constants 0 and 1
  Kind kind;
  bool rational;          // constants: num/den exact
  std::uint16_t flags;
  std::uint32_t num_args;
  std::uint32_t id;
  std::int32_t exponent;  // kPow
  std::uint64_t hash;
  mutable const Node* term_base;  // Mul with coefficient: the Mul without it
};
static_assert(sizeof(Node) == 32);
}  // namespace detail

class Expr {
 public:
  Expr();          // constant 0
  Expr(double v);  // NOLINT: implicit so model code reads 2.0 * x
  Expr(int v);     // NOLINT

  // The symbol with this name; the same name always gives the same node.
  // Precondition: name is non-empty.
  static Expr Symbol(std::string_view name);
  // The exact constant num/den. Precondition: den != 0.
  static Expr Rational(std::int64_t num, std::int64_t den);
  // The node with this id in the current graph. Precondition: id < NodeCount().
  static Expr FromId(std::uint32_t id);

  Kind kind() const { return node_->kind; }
  std::uint32_t id() const { return node_->id; }
  // Structural hash, cached in the node (depends on creation order).
  std::uint64_t hash() const { return node_->hash; }

  bool is_constant() const { return node_->kind == Kind::kConstant; }
  bool is_symbol() const { return node_->kind == Kind::kSymbol; }
  // Constants only (throws std::logic_error otherwise).
  double constant_value() const;
  long double constant_value_long() const;  // num/den in long double if exact
  bool is_rational() const;                 // constants only
  std::int64_t numerator() const;           // rational constants only
  std::int64_t denominator() const;         // rational constants only
  // Structural: true only for the constants 0 and 1.
  bool IsZero() const { return (node_->flags & detail::Node::kZero) != 0; }
  bool IsOne() const { return (node_->flags & detail::Node::kOne) != 0; }

  std::string_view symbol_name() const;  // symbols only
  std::span<const Expr> args() const {
    return {std::launder(reinterpret_cast<const Expr*>(node_ + 1)), node_->num_args};
  }
  int exponent() const;  // kPow only

  bool operator==(const Expr& other) const { return node_ == other.node_; }

  // Readable infix, deterministic and independent of construction order
  // (operands of + and * are listed in text order). Shared sub-expressions are
  // printed in full (a tree); any sub-expression text past 8192 characters is
  // cut with "...", which bounds time and memory on large shared DAGs.
  std::string ToString() const;

  const detail::Node* node() const { return node_; }

 private:
  explicit Expr(const detail::Node* node) : node_(node) {}
  friend class ExprFactory;
  const detail::Node* node_;
};

// Number of nodes of the current graph (ids are 0 .. NodeCount()-1).
std::uint32_t NodeCount();

Expr operator+(Expr a, Expr b);
Expr operator-(Expr a, Expr b);
Expr operator*(Expr a, Expr b);
Expr operator/(Expr a, Expr b);  // throws std::invalid_argument if b is 0
Expr operator-(Expr a);
Expr& operator+=(Expr& a, Expr b);
Expr& operator-=(Expr& a, Expr b);
Expr& operator*=(Expr& a, Expr b);
Expr& operator/=(Expr& a, Expr b);

// n-ary forms (one canonicalisation for the whole list).
Expr Sum(std::span<const Expr> terms);
Expr Product(std::span<const Expr> factors);

Expr sin(Expr x);
Expr cos(Expr x);
Expr sqrt(Expr x);
Expr abs(Expr x);
Expr pow(Expr x, int n);  // throws std::invalid_argument for 0^-n
Expr square(Expr x);
Expr less(Expr a, Expr b);               // 1 if a < b else 0
Expr select(Expr cond, Expr a, Expr b);  // branch-free guard: cond != 0 ? a : b

// For Mul: the coefficient (1 if none) and the product of the other factors
// (1 if none). For any other node: (1, x). x == coefficient * rest.
struct SplitCoefficient {
  Expr coefficient;
  Expr rest;
};
SplitCoefficient SplitCoeff(Expr x);

// Strict weak order by node id (creation order).
struct ExprIdLess {
  bool operator()(const Expr& a, const Expr& b) const { return a.id() < b.id(); }
};

}  // namespace bipedgen::symbolic

template <>
struct std::hash<bipedgen::symbolic::Expr> {
  std::size_t operator()(const bipedgen::symbolic::Expr& e) const noexcept {
    return static_cast<std::size_t>(e.hash());
  }
};
