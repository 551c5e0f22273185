#include "derive/symbolic/kernel.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <iterator>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include <fmt/format.h>

#include "derive/symbolic/print.h"
#include "derive/symbolic/small_vec.h"
#include "derive/symbolic/traversal.h"

namespace bipedgen::symbolic {
namespace {

bool IsIdentifier(std::string_view s) {
  if (s.empty()) return false;
  auto alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  if (!alpha(s[0])) return false;
  return std::all_of(s.begin(), s.end(), [&](char c) { return alpha(c) || (c >= '0' && c <= '9'); });
}

bool IsQualifiedIdentifier(std::string_view s) {
  std::size_t start = 0;
  while (true) {
    std::size_t pos = s.find("::", start);
    if (!IsIdentifier(s.substr(start, pos == std::string_view::npos ? pos : pos - start))) return false;
    if (pos == std::string_view::npos) return true;
    start = pos + 2;
  }
}

bool HasCoefficient(Expr e) { return e.kind() == Kind::kMul && e.args()[0].is_constant(); }

// ------------------------------------------------------------ structural ranks

// A total order on the DAG's nodes that depends on structure only: by height,
// then kind, payload, and the (sorted, for + and *) ranks of the children.
// Computed bottom-up, one level at a time: a node is compared through its
// children's ranks, never by walking their sub-DAGs. The rank doubles as a
// dense index 0..size()-1 for the scheduler's per-node arrays.
class Ranker {
 public:
  explicit Ranker(std::span<const Expr> roots) {
    std::vector<Expr> topo = TopologicalOrder(roots);
    const auto n = static_cast<std::uint32_t>(topo.size());
    // rank_ holds topological positions until the ranks are known.
    std::vector<std::uint32_t> height(n);
    std::uint32_t max_height = 0;
    std::size_t edges = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
      Expr e = topo[i];
      std::uint32_t h = 0;
      for (const Expr& a : e.args()) h = std::max(h, height[rank_.at(a)] + 1);
      height[i] = h;
      max_height = std::max(max_height, h);
      edges += e.args().size();
      rank_.set(e, i);
    }
    // Counting sort by height.
    std::vector<std::uint32_t> level_begin(static_cast<std::size_t>(max_height) + 2, 0);
    for (std::uint32_t h : height) ++level_begin[h + 1];
    for (std::size_t l = 1; l < level_begin.size(); ++l) level_begin[l] += level_begin[l - 1];
    std::vector<std::uint32_t> by_level(n);
    {
      std::vector<std::uint32_t> fill(level_begin.begin(), level_begin.end() - 1);
      for (std::uint32_t i = 0; i < n; ++i) by_level[fill[height[i]]++] = i;
    }
    std::vector<std::uint32_t> rank_of(n);  // by topological position
    nodes_.resize(n);
    kid_begin_.assign(static_cast<std::size_t>(n) + 1, 0);
    kids_.reserve(edges);
    std::vector<Item> items;
    std::vector<std::uint32_t> scratch;
    std::uint32_t next = 0;
    for (std::uint32_t l = 0; l <= max_height; ++l) {
      items.clear();
      scratch.clear();
      for (std::uint32_t k = level_begin[l]; k < level_begin[l + 1]; ++k) {
        Expr e = topo[by_level[k]];
        Item item{e, by_level[k], static_cast<std::uint32_t>(scratch.size()),
                  static_cast<std::uint32_t>(e.args().size()), 0, 0};
        for (const Expr& a : e.args()) scratch.push_back(rank_of[rank_.at(a)]);
        if (e.kind() == Kind::kAdd || e.kind() == Kind::kMul) {
          std::sort(scratch.begin() + item.kid_begin, scratch.end());
        }
        // Sort keys: kind and exponent, then the first two children's ranks
        // (+1, so that a missing child sorts first, as a shorter sequence).
        item.head = static_cast<std::uint64_t>(e.kind()) << 56;
        if (e.kind() == Kind::kPow) {
          item.head |= static_cast<std::uint64_t>(static_cast<std::uint32_t>(e.exponent()) ^ 0x80000000u);
        }
        const std::uint32_t* kids = scratch.data() + item.kid_begin;
        std::uint64_t first = item.kid_count > 0 ? std::uint64_t{kids[0]} + 1 : 0;
        std::uint64_t second = item.kid_count > 1 ? std::uint64_t{kids[1]} + 1 : 0;
        item.kids2 = first << 32 | second;
        items.push_back(item);
      }
      std::sort(items.begin(), items.end(),
                [&scratch](const Item& a, const Item& b) { return Less(a, b, scratch); });
      for (const Item& item : items) {
        rank_of[item.topo] = next;
        nodes_[next] = item.e;
        auto first = scratch.begin() + item.kid_begin;
        auto begin = kids_.insert(kids_.end(), first, first + item.kid_count);
        std::sort(begin, kids_.end());  // children in rank order (traversal)
        kid_begin_[next + 1] = static_cast<std::uint32_t>(kids_.size());
        ++next;
      }
    }
    for (std::uint32_t r = 0; r < n; ++r) rank_.set(nodes_[r], r);
    edges_ = edges;
  }

  std::uint32_t rank(Expr e) const { return rank_.at(e); }
  bool contains(Expr e) const { return rank_.contains(e); }
  Expr node(std::uint32_t r) const { return nodes_[r]; }
  // The children's ranks, ascending.
  std::span<const std::uint32_t> kids(std::uint32_t r) const {
    return {kids_.data() + kid_begin_[r], kid_begin_[r + 1] - kid_begin_[r]};
  }
  std::size_t size() const { return nodes_.size(); }
  std::size_t edges() const { return edges_; }

 private:
  struct Item {
    Expr e;
    std::uint32_t topo;
    std::uint32_t kid_begin;  // in the level's scratch
    std::uint32_t kid_count;
    std::uint64_t head;   // kind, exponent (order-preserving)
    std::uint64_t kids2;  // the first two children's ranks
  };

  // By kind, payload, then the children's ranks lexicographically; the keys
  // decide most comparisons without touching the nodes.
  static bool Less(const Item& a, const Item& b, const std::vector<std::uint32_t>& kids) {
    if (a.head != b.head) return a.head < b.head;
    switch (a.e.kind()) {
      case Kind::kConstant: {
        double va = a.e.constant_value(), vb = b.e.constant_value();
        if (va != vb) return va < vb;
        if (a.e.is_rational() != b.e.is_rational()) return a.e.is_rational();
        if (a.e.is_rational() && a.e.numerator() != b.e.numerator()) return a.e.numerator() < b.e.numerator();
        if (a.e.is_rational()) return a.e.denominator() < b.e.denominator();
        return false;
      }
      case Kind::kSymbol:
        return a.e.symbol_name() < b.e.symbol_name();
      default:
        break;
    }
    if (a.kids2 != b.kids2) return a.kids2 < b.kids2;
    if (a.kid_count <= 2 || b.kid_count <= 2) return a.kid_count < b.kid_count;
    const std::uint32_t* ka = kids.data() + a.kid_begin;
    const std::uint32_t* kb = kids.data() + b.kid_begin;
    return std::lexicographical_compare(ka, ka + a.kid_count, kb, kb + b.kid_count);
  }

  NodeMap<std::uint32_t> rank_;
  std::vector<Expr> nodes_;  // by rank
  std::vector<std::uint32_t> kid_begin_;
  std::vector<std::uint32_t> kids_;
  std::size_t edges_ = 0;
};

// ------------------------------------------------------------ the builder

// A value in the schedule: a temporary, an input element or a constant,
// packed in 32 bits (kind in the top two bits, then an index: the
// instruction, the input table entry or the constant table entry).
using Code = std::uint32_t;
constexpr Code kKindShift = 30;
constexpr Code kTemporaryCode = 0u << kKindShift;
constexpr Code kInputCode = 1u << kKindShift;
constexpr Code kConstantCode = 2u << kKindShift;
constexpr Code kIndexMask = (1u << kKindShift) - 1;
constexpr Code kNone = 0xffffffffu;  // an unused operand slot
constexpr Code kUnset = 0xfffffffeu;

constexpr Code CodeKind(Code c) { return c >> kKindShift; }
constexpr std::uint32_t CodeIndex(Code c) { return c & kIndexMask; }
constexpr bool IsTemporary(Code c) { return c != kNone && c != kUnset && CodeKind(c) == 0; }

struct InputElement {
  int argument;
  int element;
};

// The schedule in compact form (16 bytes an instruction).
struct Instr {
  Code a, b, c;
  OpCode op;
};

struct CompactProgram {
  std::vector<Instr> instructions;  // live, numbered in program order
  std::vector<Code> outputs;
  std::vector<double> constants;
  std::vector<InputElement> inputs;
  std::vector<Division> divisions;
  OpCounts ops;
};

std::uint64_t Mix64(std::uint64_t h) {
  h ^= h >> 30;  // splitmix64 finaliser
  h *= 0xbf58476d1ce4e5b9ULL;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebULL;
  return h ^ (h >> 31);
}

std::uint64_t HashInstr(OpCode op, Code a, Code b, Code c) {
  std::uint64_t h = (static_cast<std::uint64_t>(a) << 32 | b) * 0x9e3779b97f4a7c15ULL;
  h ^= (static_cast<std::uint64_t>(c) << 8 | static_cast<std::uint64_t>(op)) * 0xc2b2ae3d27d4eb4fULL;
  return Mix64(h);
}

void CountOp(OpCode op, OpCounts& c) {
  switch (op) {
    case OpCode::kAdd: ++c.add; break;
    case OpCode::kSub: ++c.sub; break;
    case OpCode::kMul: ++c.mul; break;
    case OpCode::kDiv: ++c.div; break;
    case OpCode::kNeg: ++c.neg; break;
    case OpCode::kSin: ++c.sin; break;
    case OpCode::kCos: ++c.cos; break;
    case OpCode::kSqrt: ++c.sqrt; break;
    case OpCode::kAbs: ++c.abs; break;
    case OpCode::kLess: ++c.compare; break;
    case OpCode::kSelect: ++c.select; break;
  }
}

// The spec's input symbols with their codes, validated.
struct Inputs {
  std::vector<InputElement> elements;  // by code index
  std::vector<Expr> symbols;           // by code index
};

Inputs ValidateInputs(const KernelSpec& spec) {
  auto fail = [&](const std::string& what, const std::string& hint) {
    throw std::invalid_argument(fmt::format("KernelSpec '{}': {} (hint: {})", spec.name, what, hint));
  };
  if (!IsIdentifier(spec.name)) fail(fmt::format("name '{}' is not a C++ identifier", spec.name), "use UpperCamel");
  if (!IsQualifiedIdentifier(spec.ns)) fail(fmt::format("namespace '{}' is not a C++ namespace", spec.ns), "e.g. bipedgen::kernels");
  if (spec.outputs.empty()) fail("no outputs", "add at least one KernelOutput");
  Inputs inputs;
  NodeSet seen;
  std::unordered_set<std::string_view> names = {"out"};
  for (std::size_t a = 0; a < spec.arguments.size(); ++a) {
    const KernelArgument& arg = spec.arguments[a];
    if (!IsIdentifier(arg.name)) fail(fmt::format("argument name '{}' is not a C++ identifier", arg.name), "use snake_case");
    if (!names.insert(arg.name).second) fail(fmt::format("argument name '{}' is used twice (or is 'out')", arg.name), "rename it");
    if (!arg.element_names.empty() && arg.element_names.size() != arg.symbols.size()) {
      fail(fmt::format("argument '{}' has {} symbols but {} element names", arg.name, arg.symbols.size(),
                       arg.element_names.size()),
           "give one name per symbol or none");
    }
    for (std::size_t i = 0; i < arg.symbols.size(); ++i) {
      Expr s = arg.symbols[i];
      if (!s.is_symbol()) fail(fmt::format("element {} of argument '{}' is not a symbol: {}", i, arg.name, s.ToString()), "arguments hold symbols");
      if (!seen.insert(s)) {
        fail(fmt::format("symbol '{}' appears twice in the arguments", s.symbol_name()), "each symbol is one element");
      }
      inputs.elements.push_back({static_cast<int>(a), static_cast<int>(i)});
      inputs.symbols.push_back(s);
    }
  }
  return inputs;
}

class Lowering {
 public:
  Lowering(const KernelSpec& spec, Inputs inputs, std::span<const Expr> roots)
      : spec_(spec), ranker_(roots), inputs_(std::move(inputs.elements)) {
    const std::size_t n = ranker_.size();
    value_.assign(n, kUnset);
    magnitude_.assign(n, kUnset);
    input_.assign(n, kUnset);
    entered_.assign(n, 0);
    for (std::size_t i = 0; i < inputs.symbols.size(); ++i) {
      if (ranker_.contains(inputs.symbols[i])) {
        input_[ranker_.rank(inputs.symbols[i])] = kInputCode | static_cast<Code>(i);
      }
    }
    // How many products divide by each negative power: a power that several
    // divide by is inverted once and multiplied (Divide).
    divisors_.assign(n, 0);
    sums_by_first_kid_.resize(n);
    for (std::uint32_t r = 0; r < n; ++r) {
      if (ranker_.node(r).kind() != Kind::kMul) continue;
      for (std::uint32_t f : ranker_.kids(r)) {
        const Expr x = ranker_.node(f);
        if (x.kind() == Kind::kPow && x.exponent() < 0 && divisors_[f] < 2) ++divisors_[f];
      }
    }
    // About two instructions a node; the table grows when 3/4 full.
    instructions_.reserve(3 * ranker_.size() + 16);
    table_.assign(std::bit_ceil(4 * ranker_.size() + 16), -1);
    constant_table_.assign(64, -1);
  }

  Code Lower(Expr root) {
    const std::uint32_t rr = ranker_.rank(root);
    if (value_[rr] != kUnset) return value_[rr];
    std::vector<Frame>& stack = stack_;
    auto push = [&](std::uint32_t r) {
      entered_[r] = 1;
      auto kids = ranker_.kids(r);
      stack.push_back({r, 0, static_cast<std::uint32_t>(kids.size())});
    };
    push(rr);
    while (!stack.empty()) {
      Frame& top = stack.back();
      if (top.next < top.end) {
        std::uint32_t child = ranker_.kids(top.node)[top.next++];
        if (!entered_[child]) push(child);
        continue;
      }
      std::uint32_t done = top.node;
      stack.pop_back();
      value_[done] = LowerNode(done);
    }
    return value_[rr];
  }

  // Removes dead instructions (values lowered but only used through their
  // magnitude or a fused division) and numbers the rest in program order.
  CompactProgram Finish(std::span<const Code> outputs) {
    const std::size_t n = instructions_.size();
    // number[i]: 1 if instruction i is live, then its number in the program.
    std::vector<std::uint32_t> number(n, 0);
    auto mark = [&](Code o) {
      if (IsTemporary(o)) number[CodeIndex(o)] = 1;
    };
    for (Code o : outputs) mark(o);
    for (std::size_t i = n; i-- > 0;) {
      if (!number[i]) continue;
      mark(instructions_[i].a);
      mark(instructions_[i].b);
      mark(instructions_[i].c);
    }
    CompactProgram p;
    auto remap = [&](Code o) { return IsTemporary(o) ? kTemporaryCode | number[CodeIndex(o)] : o; };
    std::size_t next_division = 0, count = 0;
    for (std::size_t i = 0; i < n; ++i) {  // compacts in place: operands precede their uses
      while (next_division < divisions_.size() && divisions_[next_division].instruction < static_cast<int>(i)) {
        ++next_division;
      }
      if (!number[i]) continue;
      Instr in = instructions_[i];
      in.a = remap(in.a);
      in.b = remap(in.b);
      in.c = remap(in.c);
      number[i] = static_cast<std::uint32_t>(count);
      if (next_division < divisions_.size() && divisions_[next_division].instruction == static_cast<int>(i)) {
        Division division = std::move(divisions_[next_division]);
        division.instruction = static_cast<int>(count);
        p.divisions.push_back(std::move(division));
      }
      CountOp(in.op, p.ops);
      instructions_[count++] = in;
    }
    instructions_.resize(count);
    p.instructions = std::move(instructions_);
    p.outputs.reserve(outputs.size());
    for (Code o : outputs) p.outputs.push_back(remap(o));
    p.constants = std::move(constants_);
    p.inputs = std::move(inputs_);
    return p;
  }

 private:
  // constants < inputs < temporaries, then by index, element, value bits.
  bool OperandLess(Code a, Code b) const {
    if (CodeKind(a) != CodeKind(b)) return CodeKind(a) > CodeKind(b);
    switch (CodeKind(a)) {
      case 0:
        return CodeIndex(a) < CodeIndex(b);
      case 1: {
        const InputElement& x = inputs_[CodeIndex(a)];
        const InputElement& y = inputs_[CodeIndex(b)];
        if (x.argument != y.argument) return x.argument < y.argument;
        return x.element < y.element;
      }
      default:
        return std::bit_cast<std::uint64_t>(constants_[CodeIndex(a)]) <
               std::bit_cast<std::uint64_t>(constants_[CodeIndex(b)]);
    }
  }

  Code Constant(double v) {
    if (v == 0.0) v = 0.0;
    std::uint64_t bits = std::bit_cast<std::uint64_t>(v);
    std::size_t mask = constant_table_.size() - 1;
    std::size_t slot = Mix64(bits) & mask;
    while (constant_table_[slot] >= 0) {
      if (std::bit_cast<std::uint64_t>(constants_[static_cast<std::size_t>(constant_table_[slot])]) == bits) {
        return kConstantCode | static_cast<Code>(constant_table_[slot]);
      }
      slot = (slot + 1) & mask;
    }
    auto index = static_cast<std::int32_t>(constants_.size());
    constants_.push_back(v);
    constant_table_[slot] = index;
    if (2 * constants_.size() > constant_table_.size()) {
      std::vector<std::int32_t> table(constant_table_.size() * 2, -1);
      std::size_t m = table.size() - 1;
      for (std::size_t i = 0; i < constants_.size(); ++i) {
        std::size_t s = Mix64(std::bit_cast<std::uint64_t>(constants_[i])) & m;
        while (table[s] >= 0) s = (s + 1) & m;
        table[s] = static_cast<std::int32_t>(i);
      }
      constant_table_ = std::move(table);
    }
    return kConstantCode | static_cast<Code>(index);
  }

  // Value numbering through an open-addressing table of instruction indices.
  Code Emit(OpCode op, Code a, Code b = kNone, Code c = kNone) {
    if ((op == OpCode::kAdd || op == OpCode::kMul) && OperandLess(b, a)) std::swap(a, b);
    std::size_t mask = table_.size() - 1;
    std::size_t slot = HashInstr(op, a, b, c) & mask;
    while (table_[slot] >= 0) {
      const Instr& in = instructions_[static_cast<std::size_t>(table_[slot])];
      if (in.op == op && in.a == a && in.b == b && in.c == c) return kTemporaryCode | static_cast<Code>(table_[slot]);
      slot = (slot + 1) & mask;
    }
    if (instructions_.size() >= kIndexMask) throw std::logic_error("symbolic: too many instructions in Schedule");
    auto index = static_cast<std::int32_t>(instructions_.size());
    instructions_.push_back({a, b, c, op});
    table_[slot] = index;
    if (4 * instructions_.size() > 3 * table_.size()) Rehash();
    return kTemporaryCode | static_cast<Code>(index);
  }

  void Rehash() {
    std::vector<std::int32_t> table(table_.size() * 2, -1);
    std::size_t mask = table.size() - 1;
    for (std::size_t i = 0; i < instructions_.size(); ++i) {
      const Instr& in = instructions_[i];
      std::size_t slot = HashInstr(in.op, in.a, in.b, in.c) & mask;
      while (table[slot] >= 0) slot = (slot + 1) & mask;
      table[slot] = static_cast<std::int32_t>(i);
    }
    table_ = std::move(table);
  }

  Code Value(Expr e) const { return value_[ranker_.rank(e)]; }

  // op^n for n >= 1 by repeated squaring, top bit first: x^3 = (x*x)*x.
  Code PowChain(Code op, int n) {
    Code result = op;
    int top = std::bit_width(static_cast<unsigned>(n)) - 1;
    for (int bit = top - 1; bit >= 0; --bit) {
      result = Emit(OpCode::kMul, result, result);
      if ((n >> bit) & 1) result = Emit(OpCode::kMul, result, op);
    }
    return result;
  }

  struct Base {
    Expr base;
    int power;
    bool shared;  // several products divide by this power
  };
  // numerator / (product of the bases' powers); numerator kNone for 1. A lone
  // shared power becomes one reciprocal and a product per use: x/m, y/m,
  // z/m -> r = 1/m, x*r, y*r, z*r (a division costs several products).
  Code Divide(Code numerator, std::span<const Base> bases) {
    Code den = kNone;
    for (const Base& b : bases) {
      Code p = PowChain(Value(b.base), b.power);
      den = den == kNone ? p : Emit(OpCode::kMul, den, p);
    }
    const bool reciprocal = numerator == kNone || (bases.size() == 1 && bases[0].shared);
    const std::size_t before = instructions_.size();
    const Code quotient = Emit(OpCode::kDiv, reciprocal ? Constant(1.0) : numerator, den);
    if (CodeIndex(quotient) >= before) {  // a new division: record what it divides by
      Division division{static_cast<int>(CodeIndex(quotient)), Expr(1), {}, {}};
      detail::SmallVec<Expr, 8> parts;
      for (const Base& b : bases) {
        division.factors.push_back(b.base);
        division.powers.push_back(b.power);
        parts.push_back(pow(b.base, b.power));
      }
      division.denominator = Product(parts.span());
      divisions_.push_back(std::move(division));
    }
    return reciprocal && numerator != kNone ? Emit(OpCode::kMul, numerator, quotient) : quotient;
  }

  // The product node r: its value, its magnitude |c|*rest (for subtraction),
  // or its rest without the coefficient (for a factored coefficient).
  enum class Part { kValue, kMagnitude, kRest };
  Code LowerProduct(std::uint32_t r, Part part) {
    Expr e = ranker_.node(r);
    double c = HasCoefficient(e) ? e.args()[0].constant_value() : 1.0;
    Code num = kNone;
    detail::SmallVec<Base, 8> dens;
    for (std::uint32_t fr : ranker_.kids(r)) {  // the factors in rank order
      Expr f = ranker_.node(fr);
      if (f.is_constant()) continue;  // the coefficient
      if (f.kind() == Kind::kPow && f.exponent() < 0) {
        dens.push_back({f.args()[0], -f.exponent(), divisors_[fr] > 1});
      } else {
        num = num == kNone ? value_[fr] : Emit(OpCode::kMul, num, value_[fr]);
      }
    }
    double k = part == Part::kValue ? c : part == Part::kMagnitude ? std::abs(c) : 1.0;
    bool negate = k == -1.0;
    if (negate) k = 1.0;
    if (k != 1.0) num = num != kNone ? Emit(OpCode::kMul, Constant(k), num) : Constant(k);
    Code result;
    if (!dens.empty()) {
      if (num == kNone && negate) {
        num = Constant(-1.0);
        negate = false;
      }
      result = Divide(num, dens.span());
    } else {
      result = num;
    }
    return negate ? Emit(OpCode::kNeg, result) : result;
  }

  // |term| for a term with negative coefficient (memoised).
  Code Magnitude(std::uint32_t term) {
    if (magnitude_[term] == kUnset) magnitude_[term] = LowerProduct(term, Part::kMagnitude);
    return magnitude_[term];
  }

  // Signed parts -> one operand: the first positive part leads, the others are
  // added or subtracted in order; all negative -> negate the first.
  struct Signed {
    bool negative;
    Code magnitude;
  };
  // constant: the sum's constant term, 0 if none (a sum's constant is never 0).
  Code Accumulate(std::span<const Signed> parts, double constant) {
    auto lead = std::find_if(parts.begin(), parts.end(), [](const Signed& p) { return !p.negative; });
    Code acc;
    std::size_t used = parts.size();
    if (lead != parts.end()) {
      acc = lead->magnitude;
      used = static_cast<std::size_t>(lead - parts.begin());
    } else if (constant > 0) {
      acc = Constant(constant);
      constant = 0;
    } else {
      acc = Emit(OpCode::kNeg, parts[0].magnitude);
      used = 0;
    }
    for (std::size_t i = 0; i < parts.size(); ++i) {
      if (i == used) continue;
      acc = Emit(parts[i].negative ? OpCode::kSub : OpCode::kAdd, acc, parts[i].magnitude);
    }
    if (constant != 0) {
      acc = constant > 0 ? Emit(OpCode::kAdd, acc, Constant(constant)) : Emit(OpCode::kSub, acc, Constant(-constant));
    }
    return acc;
  }

  static double CoefficientOf(Expr t) { return HasCoefficient(t) ? t.args()[0].constant_value() : 1.0; }

  // Terms sharing a coefficient magnitude |c| != 1 are summed first and
  // multiplied once: 0.4*a - 0.4*b -> 0.4*(a - b). The terms of magnitude 1
  // are added first, in rank order, then the others, each group at its first
  // term, its terms in rank order.
  //
  // Flattening makes a chain's points p_k = p_(k-1) + d_k sums of every link,
  // which would otherwise be added up anew for each point: a sum whose terms
  // include all of a sum lowered before starts from that one's value, and
  // sums with the same leading unit terms share those partial sums.
  Code LowerSum(std::uint32_t r) {
    const auto kids = ranker_.kids(r);
    const std::uint32_t part = LargestLoweredPart(r);
    const auto reused = part == kNoSum ? decltype(kids){} : ranker_.kids(part);
    double constant = 0;
    detail::SmallVec<std::uint32_t, 16> terms;  // ranks, in rank order
    for (std::uint32_t t : kids) {
      if (std::binary_search(reused.begin(), reused.end(), t)) continue;
      Expr x = ranker_.node(t);
      if (x.is_constant()) {
        constant = x.constant_value();
      } else {
        terms.push_back(t);
      }
    }
    sums_by_first_kid_[kids[0]].push_back(r);
    const std::size_t n = terms.size();
    // Groups of equal magnitude != 1: sorted by (magnitude, position), each
    // group is a run of `order`; it is lowered at its first term.
    detail::SmallVec<double, 16> magnitude;
    detail::SmallVec<std::uint32_t, 16> order;
    for (std::size_t i = 0; i < n; ++i) {
      magnitude.push_back(std::abs(CoefficientOf(ranker_.node(terms[i]))));
      order.push_back(static_cast<std::uint32_t>(i));
    }
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
      std::uint64_t ma = std::bit_cast<std::uint64_t>(magnitude[a]), mb = std::bit_cast<std::uint64_t>(magnitude[b]);
      return ma != mb ? ma < mb : a < b;
    });
    // run_begin[i], run_end[i]: the run of `order` holding term i's group, for
    // the group's first term; other members are marked by run_end == 0.
    detail::SmallVec<std::uint32_t, 16> run_begin, run_end;
    for (std::size_t i = 0; i < n; ++i) {
      run_begin.push_back(0);
      run_end.push_back(0);
    }
    for (std::size_t k = 0; k < n;) {
      std::size_t end = k + 1;
      if (magnitude[order[k]] != 1.0) {
        while (end < n && magnitude[order[end]] == magnitude[order[k]]) ++end;
      }
      run_begin[order[k]] = static_cast<std::uint32_t>(k);
      run_end[order[k]] = static_cast<std::uint32_t>(end);
      k = end;
    }
    auto single = [&](std::uint32_t t) {  // a term in no group: subtracted by its magnitude if negative
      const bool negative = CoefficientOf(ranker_.node(t)) < 0;
      return Signed{negative, negative ? Magnitude(t) : value_[t]};
    };
    detail::SmallVec<Signed, 16> parts;
    if (part != kNoSum) parts.push_back({false, value_[part]});
    for (std::size_t i = 0; i < n; ++i)
      if (magnitude[i] == 1.0) parts.push_back(single(terms[i]));
    detail::SmallVec<Signed, 16> inner;
    for (std::size_t i = 0; i < n; ++i) {
      if (run_end[i] == 0 || magnitude[i] == 1.0) continue;  // lowered with its group, or above
      if (run_end[i] - run_begin[i] == 1) {
        parts.push_back(single(terms[i]));
        continue;
      }
      inner.clear();
      bool any_positive = false;
      for (std::uint32_t k = run_begin[i]; k < run_end[i]; ++k) {
        std::uint32_t tj = terms[order[k]];
        bool neg = CoefficientOf(ranker_.node(tj)) < 0;
        any_positive = any_positive || !neg;
        inner.push_back({neg, LowerProduct(tj, Part::kRest)});
      }
      if (!any_positive) {
        for (Signed& p : inner) p.negative = false;
      }
      Code sum = Accumulate(inner.span(), 0);
      parts.push_back({!any_positive, Emit(OpCode::kMul, Constant(magnitude[i]), sum)});
    }
    return Accumulate(parts.span(), constant);
  }

  static constexpr std::uint32_t kNoSum = 0xffffffffu;

  // The lowered sum with the most terms, all of them terms of sum r (kNoSum if
  // none). Candidates are found by their first (lowest-rank) term, one of r's.
  std::uint32_t LargestLoweredPart(std::uint32_t r) const {
    const auto kids = ranker_.kids(r);
    std::uint32_t best = kNoSum;
    std::size_t best_size = 1;
    for (std::uint32_t k : kids) {
      for (std::uint32_t candidate : sums_by_first_kid_[k]) {
        const auto part = ranker_.kids(candidate);
        if (part.size() <= best_size || part.size() >= kids.size()) continue;
        if (std::includes(kids.begin(), kids.end(), part.begin(), part.end())) {
          best = candidate;
          best_size = part.size();
        }
      }
    }
    return best;
  }

  Code LowerNode(std::uint32_t r) {
    Expr e = ranker_.node(r);
    auto args = e.args();
    switch (e.kind()) {
      case Kind::kConstant:
        return Constant(e.constant_value());
      case Kind::kSymbol: {
        if (input_[r] == kUnset) {
          throw std::invalid_argument(fmt::format(
              "Schedule({}): symbol '{}' is used by an output but is not an element of any argument "
              "(hint: add it to a KernelArgument or substitute it first)",
              spec_.name, e.symbol_name()));
        }
        return input_[r];
      }
      case Kind::kAdd:
        return LowerSum(r);
      case Kind::kMul:
        return LowerProduct(r, Part::kValue);
      case Kind::kPow:
        if (e.exponent() > 0) return PowChain(Value(args[0]), e.exponent());
        {
          Base base{args[0], -e.exponent(), false};  // no numerator: a reciprocal either way
          return Divide(kNone, std::span<const Base>(&base, 1));
        }
      case Kind::kSin:
        return Emit(OpCode::kSin, Value(args[0]));
      case Kind::kCos:
        return Emit(OpCode::kCos, Value(args[0]));
      case Kind::kSqrt:
        return Emit(OpCode::kSqrt, Value(args[0]));
      case Kind::kAbs:
        return Emit(OpCode::kAbs, Value(args[0]));
      case Kind::kLess:
        return Emit(OpCode::kLess, Value(args[0]), Value(args[1]));
      case Kind::kSelect:
        return Emit(OpCode::kSelect, Value(args[0]), Value(args[1]), Value(args[2]));
    }
    throw std::logic_error("symbolic: unknown node kind in Schedule");
  }

  struct Frame {
    std::uint32_t node;
    std::uint32_t next;  // kids of node still to visit: [next, end)
    std::uint32_t end;
  };

  const KernelSpec& spec_;
  Ranker ranker_;
  std::vector<InputElement> inputs_;  // by input code index
  std::vector<Code> value_;           // by rank
  std::vector<Code> magnitude_;       // by rank
  std::vector<std::uint8_t> divisors_;  // by rank: products dividing by a negative power, up to 2
  std::vector<Code> input_;           // by rank: the symbol's input code
  std::vector<std::vector<std::uint32_t>> sums_by_first_kid_;  // by rank: the lowered sums it is the first term of
  std::vector<std::uint8_t> entered_;
  std::vector<Frame> stack_;
  std::vector<Instr> instructions_;
  std::vector<Division> divisions_;  // by increasing instruction
  std::vector<std::int32_t> table_;  // open addressing: instruction index or -1
  std::vector<double> constants_;
  std::vector<std::int32_t> constant_table_;
};

std::string ElementName(const KernelArgument& arg, std::size_t i) {
  return arg.element_names.empty() ? std::string(arg.symbols[i].symbol_name()) : arg.element_names[i];
}

// ------------------------------------------------------------ printing
// Text is appended to one string per file; no per-line temporaries.

void AppendInt(std::string& out, long long v) {
  char buf[24];
  auto res = std::to_chars(buf, buf + sizeof(buf), v);
  out.append(buf, res.ptr);
}

void AppendHex16(char* out, std::uint64_t v) {
  const char* digits = "0123456789abcdef";
  for (int i = 15; i >= 0; --i) {
    out[i] = digits[v & 0xf];
    v >>= 4;
  }
}

std::string UpperCamel(std::string_view snake) {
  std::string out;
  bool up = true;
  for (char c : snake) {
    if (c == '_') {
      up = true;
      continue;
    }
    out += up && c >= 'a' && c <= 'z' ? static_cast<char>(c - 'a' + 'A') : c;
    up = false;
  }
  return out;
}

bool NeedsEscape(char c) { return c == '"' || c == '\\' || static_cast<unsigned char>(c) < 0x20; }

// Whether any of the 8 bytes of w needs escaping (< 0x20, '"' or '\\').
bool WordNeedsEscape(std::uint64_t w) {
  constexpr std::uint64_t kOnes = 0x0101010101010101ULL, kHigh = 0x8080808080808080ULL;
  auto has_zero = [](std::uint64_t v) { return ((v - kOnes) & ~v & kHigh) != 0; };
  bool below_space = ((w - kOnes * 0x20) & ~w & kHigh) != 0;
  return below_space || has_zero(w ^ (kOnes * '"')) || has_zero(w ^ (kOnes * '\\'));
}

void AppendJson(std::string& out, std::string_view s) {
  out.reserve(out.size() + s.size() + 2);
  out += '"';
  std::size_t start = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    while (i + 8 <= s.size()) {  // skip clean words (the common case) 8 bytes at a time
      std::uint64_t w;
      std::memcpy(&w, s.data() + i, 8);
      if (WordNeedsEscape(w)) break;
      i += 8;
    }
    if (i >= s.size()) break;
    char c = s[i];
    if (!NeedsEscape(c)) continue;
    out.append(s.substr(start, i - start));
    start = i + 1;
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default: {
        char buf[8] = {'\\', 'u', '0', '0', 0, 0, 0, 0};
        const char* digits = "0123456789abcdef";
        auto u = static_cast<unsigned char>(c);
        buf[4] = digits[u >> 4];
        buf[5] = digits[u & 0xf];
        out.append(buf, 6);
      }
    }
  }
  out.append(s.substr(start));
  out += '"';
}

// Each line of text prefixed by `indent` "// ".
void AppendComment(std::string& out, std::string_view text, std::string_view indent) {
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    out += indent;
    out += "//";
    if (!line.empty()) out += ' ';
    out += line;
    out += '\n';
    start = end + 1;
  }
}

// Appends to a string through a raw cursor: Reserve(n) once per line, then
// unchecked writes. The string is grown ahead and cut to size by Finish.
class Writer {
 public:
  explicit Writer(std::string& s) : s_(s), p_(s.data() + s.size()), end_(p_) {}
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  ~Writer() { Finish(); }

  void Reserve(std::size_t n) {
    if (static_cast<std::size_t>(end_ - p_) >= n) return;
    // In steps of 16 KiB within the capacity (each page is zeroed just before
    // it is written), doubling past it.
    std::size_t pos = static_cast<std::size_t>(p_ - s_.data());
    std::size_t capacity = s_.capacity();
    std::size_t target = pos + n <= capacity ? std::min(capacity, pos + std::max<std::size_t>(n, 16384))
                                             : std::max(pos + n, 2 * capacity);
    s_.resize(target);
    p_ = s_.data() + pos;
    end_ = s_.data() + s_.size();
  }
  void Put(std::string_view v) {
    std::memcpy(p_, v.data(), v.size());
    p_ += v.size();
  }
  void Put(char c) { *p_++ = c; }
  void Int(std::uint64_t v) { p_ = std::to_chars(p_, end_, v).ptr; }
  void Finish() {
    if (s_.data() + s_.size() != p_) s_.resize(static_cast<std::size_t>(p_ - s_.data()));
    end_ = p_;
  }

 private:
  std::string& s_;
  char* p_;
  char* end_;
};

class Printer {
 public:
  Printer(const KernelSpec& spec, const CompactProgram& program, bool tmpl)
      : spec_(spec), program_(program), tmpl_(tmpl) {
    constant_text_.reserve(program.constants.size());
    for (double v : program.constants) {
      constant_text_.push_back(FormatDouble(v));
      max_operand_ = std::max(max_operand_, constant_text_.back().size() + 10);
    }
    for (const KernelArgument& arg : spec.arguments) max_operand_ = std::max(max_operand_, arg.name.size() + 12);
    if (tmpl_) return;
    // The inputs whose sine or cosine is taken, in order of first use: the
    // source computes them together (kMathPrologue).
    angle_slot_.assign(program.inputs.size(), -1);
    for (const Instr& in : program.instructions) {
      if (!TrigOfInput(in)) continue;
      int& slot = angle_slot_[CodeIndex(in.a)];
      if (slot >= 0) continue;
      slot = static_cast<int>(angles_.size());
      angles_.push_back(in.a);
    }
    // All of one argument's elements: the batch reads the argument in place.
    const int first = angles_.empty() ? -1 : program.inputs[CodeIndex(angles_[0])].argument;
    const bool whole = first >= 0 && spec.arguments[static_cast<std::size_t>(first)].symbols.size() == angles_.size() &&
                       std::all_of(angles_.begin(), angles_.end(), [&](Code a) {
                         return program.inputs[CodeIndex(a)].argument == first;
                       });
    if (whole) {
      in_place_ = spec.arguments[static_cast<std::size_t>(first)].name;
      for (Code a : angles_) angle_slot_[CodeIndex(a)] = program.inputs[CodeIndex(a)].element;
    }
  }

  // A sine or cosine of a kernel input: the source's batch computes those.
  static bool TrigOfInput(const Instr& in) {
    return (in.op == OpCode::kSin || in.op == OpCode::kCos) && CodeKind(in.a) == 1;
  }
  // The slot of a sine's or cosine's input in the batch, or -1.
  int AngleSlot(const Instr& in) const { return !tmpl_ && TrigOfInput(in) ? angle_slot_[CodeIndex(in.a)] : -1; }

  // The batch: the angles, and their sines and cosines in one call.
  void AngleBatch(Writer& out, std::string_view indent) const {
    if (angles_.empty()) return;
    out.Reserve(3 * indent.size() + 192 + 3 * Digits(angles_.size()) + angles_.size() * (max_operand_ + 2));
    if (in_place_.empty()) {
      out.Put(indent);
      out.Put("const double bipedgen_angle[");
      out.Int(angles_.size());
      out.Put("] = {");
      for (std::size_t i = 0; i < angles_.size(); ++i) {
        if (i > 0) out.Put(", ");
        Operand(out, angles_[i], true);
      }
      out.Put("};\n");
    }
    out.Put(indent);
    out.Put("double bipedgen_sin[");
    out.Int(angles_.size());
    out.Put("], bipedgen_cos[");
    out.Int(angles_.size());
    out.Put("];\n");
    out.Put(indent);
    out.Put("bipedgen_kernel_sincos<");
    out.Int(angles_.size());
    out.Put(">(");
    out.Put(in_place_.empty() ? std::string_view("bipedgen_angle") : std::string_view(in_place_));
    out.Put(", bipedgen_sin, bipedgen_cos);\n");
  }

  // Exact lengths of what Operand and Instruction write (for reserving).
  std::size_t OperandLength(Code o, bool first) const {
    switch (CodeKind(o)) {
      case 0:
        return 1 + Digits(CodeIndex(o));
      case 1: {
        const InputElement& in = program_.inputs[CodeIndex(o)];
        return spec_.arguments[static_cast<std::size_t>(in.argument)].name.size() + 2 +
               Digits(static_cast<std::uint64_t>(in.element));
      }
      default: {
        std::size_t text = constant_text_[CodeIndex(o)].size();
        if (tmpl_) return text + 8;
        return program_.constants[CodeIndex(o)] < 0 && !first ? text + 2 : text;
      }
    }
  }
  std::size_t InstructionLength(const Instr& in) const {
    const std::size_t call = (tmpl_ ? 0 : 15) + 2;  // ["BIPEDGEN_MATH(" name ")"] or name, "(" a ")"
    const std::size_t one = tmpl_ ? 9 : 3, zero = tmpl_ ? 9 : 3;
    switch (in.op) {
      case OpCode::kAdd:
      case OpCode::kSub:
      case OpCode::kMul:
      case OpCode::kDiv:
        return OperandLength(in.a, true) + 3 + OperandLength(in.b, false);
      case OpCode::kNeg:
        return 1 + OperandLength(in.a, false);
      case OpCode::kSin:
      case OpCode::kCos:
        if (const int slot = AngleSlot(in); slot >= 0) return 14 + Digits(static_cast<std::uint64_t>(slot));  // "bipedgen_sin[" k "]"
        return call + 3 + OperandLength(in.a, true);
      case OpCode::kAbs:  // fabs in a source
        return call + (tmpl_ ? 3 : 4) + OperandLength(in.a, true);
      case OpCode::kSqrt:
        return call + 4 + OperandLength(in.a, true);
      case OpCode::kLess:  // "(" a " < " b ") ? " one " : " zero
        return 1 + OperandLength(in.a, true) + 3 + OperandLength(in.b, false) + 4 + one + 3 + zero;
      case OpCode::kSelect:  // "(" a " != " zero ") ? " b " : " c
        return 1 + OperandLength(in.a, true) + 4 + zero + 4 + OperandLength(in.b, true) + 3 +
               OperandLength(in.c, true);
    }
    return 0;
  }
  static std::size_t Digits(std::uint64_t v) {
    std::size_t n = 1;
    for (; v >= 10; v /= 10) ++n;
    return n;
  }

  // The longest text of one instruction (three operands and the syntax).
  std::size_t MaxInstruction() const { return 3 * max_operand_ + 64; }
  std::size_t MaxOperand() const { return max_operand_; }

  void Operand(Writer& out, Code o, bool first) const {
    switch (CodeKind(o)) {
      case 0:
        out.Put('t');
        out.Int(CodeIndex(o));
        return;
      case 1: {
        const InputElement& in = program_.inputs[CodeIndex(o)];
        out.Put(spec_.arguments[static_cast<std::size_t>(in.argument)].name);
        out.Put('[');
        out.Int(static_cast<std::uint64_t>(in.element));
        out.Put(']');
        return;
      }
      default: {
        const std::string& text = constant_text_[CodeIndex(o)];
        if (tmpl_) {
          out.Put("Scalar(");
          out.Put(text);
          out.Put(')');
        } else if (program_.constants[CodeIndex(o)] < 0 && !first) {
          out.Put('(');
          out.Put(text);
          out.Put(')');
        } else {
          out.Put(text);
        }
      }
    }
  }

  void Instruction(Writer& out, const Instr& in) const {
    auto binary = [&](std::string_view op) {
      Operand(out, in.a, true);
      out.Put(op);
      Operand(out, in.b, false);
    };
    auto call = [&](std::string_view name) {
      if (tmpl_) {
        out.Put(name);
      } else {  // the source's math macro (Emit): gcc's built-in, else std::
        out.Put("BIPEDGEN_MATH(");
        out.Put(name == "abs" ? "fabs" : name);
        out.Put(")");
      }
      out.Put('(');
      Operand(out, in.a, true);
      out.Put(')');
    };
    std::string_view one = tmpl_ ? "Scalar(1)" : "1.0";
    std::string_view zero = tmpl_ ? "Scalar(0)" : "0.0";
    switch (in.op) {
      case OpCode::kAdd: binary(" + "); return;
      case OpCode::kSub: binary(" - "); return;
      case OpCode::kMul: binary(" * "); return;
      case OpCode::kDiv: binary(" / "); return;
      case OpCode::kNeg:
        out.Put('-');
        Operand(out, in.a, false);
        return;
      case OpCode::kSin:
      case OpCode::kCos:
        if (const int slot = AngleSlot(in); slot >= 0) {
          out.Put(in.op == OpCode::kSin ? "bipedgen_sin[" : "bipedgen_cos[");
          out.Int(static_cast<std::uint64_t>(slot));
          out.Put(']');
        } else {
          call(in.op == OpCode::kSin ? "sin" : "cos");
        }
        return;
      case OpCode::kSqrt: call("sqrt"); return;
      case OpCode::kAbs: call("abs"); return;
      case OpCode::kLess:
        out.Put('(');
        binary(" < ");
        out.Put(") ? ");
        out.Put(one);
        out.Put(" : ");
        out.Put(zero);
        return;
      case OpCode::kSelect:
        out.Put('(');
        Operand(out, in.a, true);
        out.Put(" != ");
        out.Put(zero);
        out.Put(") ? ");
        Operand(out, in.b, true);
        out.Put(" : ");
        Operand(out, in.c, true);
        return;
    }
  }

 private:
  const KernelSpec& spec_;
  const CompactProgram& program_;
  bool tmpl_;
  std::vector<std::string> constant_text_;
  std::size_t max_operand_ = 24;  // "t" and 20 digits, with room
  std::vector<int> angle_slot_;   // per input: its slot in the batch, or -1
  std::vector<Code> angles_;      // the batch's inputs
  std::string_view in_place_;     // the argument the batch reads in place, or empty
};

// How a source calls sin, cos, sqrt and fabs. The sines and cosines of the
// kernel's inputs (the joint angles) are computed together at the top by
// bipedgen_kernel_sincos: one branch-free loop over all of them, which the
// compiler vectorises, and one range reduction for both functions of an
// angle, where the C library's sincos calls ran one after the other (a third
// of a kernel's time, docs/benchmarks.md). fdlibm's method and coefficients,
// under 1 ulp; arguments beyond 2^19 pi/2, infinities and NaN go to the C
// library, as do sin and cos of intermediate values. BIPEDGEN_KERNEL_LIBM
// selects the C library's throughout. gcc's and clang's built-ins spare the
// compiler the parse of <cmath>.
constexpr std::string_view kMathPrologue = R"(#if defined(__GNUC__)
#define BIPEDGEN_MATH(fn) __builtin_##fn
#define BIPEDGEN_MEMCPY __builtin_memcpy
#define BIPEDGEN_NOINLINE __attribute__((noinline))
#define BIPEDGEN_RESTRICT __restrict__
#else
#include <cmath>
#include <cstring>
#define BIPEDGEN_MATH(fn) std::fn
#define BIPEDGEN_MEMCPY std::memcpy
#define BIPEDGEN_NOINLINE
#define BIPEDGEN_RESTRICT
#endif
namespace {

// The batch's own reduction needs IEEE double arithmetic as written: under
// -ffast-math (or x87's extended precision) it would be folded away.
#if defined(BIPEDGEN_KERNEL_LIBM) || defined(__FAST_MATH__) || (defined(__FLT_EVAL_METHOD__) && __FLT_EVAL_METHOD__ != 0)
template <int N>
inline void bipedgen_kernel_sincos(const double* x, double* s, double* c) noexcept {
  for (int i = 0; i < N; ++i) {
    s[i] = BIPEDGEN_MATH(sin)(x[i]);
    c[i] = BIPEDGEN_MATH(cos)(x[i]);
  }
}
#else
// After fdlibm (e_rem_pio2.c, k_sin.c, k_cos.c):
// Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
// Developed at SunSoft, a Sun Microsystems, Inc. business.
// Permission to use, copy, modify, and distribute this software is freely
// granted, provided that this notice is preserved.
inline unsigned long long bipedgen_bits(double x) noexcept {
  unsigned long long b;
  BIPEDGEN_MEMCPY(&b, &x, sizeof b);
  return b;
}
inline double bipedgen_double(unsigned long long b) noexcept {
  double x;
  BIPEDGEN_MEMCPY(&x, &b, sizeof x);
  return x;
}

// sin and cos of y0 + y1, |y0| <= pi/4 (fdlibm's __kernel_sin, __kernel_cos).
inline double bipedgen_sin_kernel(double x, double y) noexcept {
  const double z = x * x, v = z * x;
  const double r = 8.33333333332248946124e-03 +
                   z * (-1.98412698298579493134e-04 +
                        z * (2.75573137070700676789e-06 +
                             z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)));
  return x - ((z * (0.5 * y - v * r) - y) - v * -1.66666666666666324348e-01);
}
inline double bipedgen_cos_kernel(double x, double y) noexcept {
  const double z = x * x;
  const double r = z * (4.16666666666666019037e-02 +
                        z * (-1.38888888888741095749e-03 +
                             z * (2.48015872894767294178e-05 +
                                  z * (-2.75573143513906633035e-07 +
                                       z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))));
  const double hz = 0.5 * z, w = 1.0 - hz;
  return w + (((1.0 - w) - hz) + (z * r - x * y));
}

// s[i] = sin(x[i]), c[i] = cos(x[i]) in one loop without branches, so that
// the compiler vectorises it. k = x 2/pi rounded to nearest by adding 1.5 2^52
// (k's low bits, the quadrant, are then the sum's); x - k pi/2 = y0 + y1 with
// pi/2 as three 33-bit parts and a tail (exact products for |k| < 2^20, x - k
// p1 exact) and the rounding errors of the next two subtractions carried
// (TwoSum): accurate also next to a multiple of pi/2. Beyond the fast path the
// loop's results are overwritten by the C library's. Not inlined: inside a
// kernel's body, gcc's basic-block vectoriser spends a third of the compile on
// the kernel's loads from the batch's arrays.
template <int N>
BIPEDGEN_NOINLINE void bipedgen_kernel_sincos(const double* BIPEDGEN_RESTRICT x, double* BIPEDGEN_RESTRICT s,
                                              double* BIPEDGEN_RESTRICT c) noexcept {
  const double kMedium = 8.23549666335736e+05;  // 2^19 pi/2
  const double kRound = 6.755399441055744e+15;  // 1.5 2^52
  unsigned long long below = ~0ULL;             // its sign bit: every |x| < kMedium (a bool flag stops gcc's vectoriser)
  for (int i = 0; i < N; ++i) {
    const double xi = x[i];
    below &= bipedgen_bits(BIPEDGEN_MATH(fabs)(xi) - kMedium);
    const double shifted = xi * 6.36619772367581382433e-01 + kRound;
    const unsigned long long k = bipedgen_bits(shifted);
    const double fk = shifted - kRound;
    const double r = xi - fk * 1.57079632673412561417e+00;
    const double a2 = fk * 6.07710050630396597660e-11;
    const double d2 = r - a2;
    const double b2 = d2 - r;
    const double e2 = (r - (d2 - b2)) - (a2 + b2);  // r - a2 = d2 + e2 exactly (TwoSum)
    const double a3 = fk * 2.02226624871116645580e-21;
    const double d3 = d2 - a3;
    const double b3 = d3 - d2;
    const double e3 = (d2 - (d3 - b3)) - (a3 + b3);  // d2 - a3 = d3 + e3 exactly
    const double low = (e2 + e3) - fk * 8.47842766036889956997e-32;
    const double y0 = d3 + low;
    const double y1 = low - (y0 - d3);
    // By the quadrant k mod 4: (s, c), (c, -s), (-s, -c), (-c, s).
    const unsigned long long sk = bipedgen_bits(bipedgen_sin_kernel(y0, y1));
    const unsigned long long ck = bipedgen_bits(bipedgen_cos_kernel(y0, y1));
    const unsigned long long odd = 0ULL - (k & 1);
    const double si = bipedgen_double(((sk & ~odd) | (ck & odd)) ^ ((k & 2) << 62));
    s[i] = xi == 0.0 ? xi : si;  // sin(-0) = -0 (the reduction gives +0)
    c[i] = bipedgen_double(((ck & ~odd) | (sk & odd)) ^ (((k + 1) & 2) << 62));
  }
  if (!(below >> 63)) {
    for (int i = 0; i < N; ++i) {
      if (!(BIPEDGEN_MATH(fabs)(x[i]) < kMedium)) {  // true for inf and NaN
        s[i] = BIPEDGEN_MATH(sin)(x[i]);
        c[i] = BIPEDGEN_MATH(cos)(x[i]);
      }
    }
  }
}
#endif

}  // namespace

)";

// Appends the banner with a placeholder digest; returns where the digest's
// 16 hex digits are, to be filled by PatchDigest once the body follows.
std::size_t AppendBanner(std::string& out, const KernelSpec& spec) {
  const std::string& regenerate = spec.regenerate.empty() ? spec.generator : spec.regenerate;
  out += "// Generated by ";
  out += spec.generator;
  out += ". Do not edit. Regenerate: ";
  out += regenerate;
  out += "\n// Digest: fnv1a64:";
  std::size_t at = out.size();
  out.append(16, '0');
  out += '\n';
  return at;
}

// Fills the digest of the text after body_begin; returns it.
std::uint64_t PatchDigest(std::string& out, std::size_t digest_at, std::size_t body_begin) {
  std::uint64_t h = Fnv1a64(std::string_view(out).substr(body_begin));
  AppendHex16(out.data() + digest_at, h);
  return h;
}

void AppendSignature(std::string& out, const KernelSpec& spec, std::string_view scalar) {
  out += "void ";
  out += spec.name;
  out += '(';
  for (const KernelArgument& arg : spec.arguments) {
    out += "const ";
    out += scalar;
    out += "* ";
    out += arg.name;
    out += ", ";
  }
  out += scalar;
  out += "* out) noexcept";
}

// The length of the instruction and output lines AppendBody writes (exact;
// the few other lines are bounded by the slack callers add).
std::size_t BodyLength(const KernelSpec& spec, const CompactProgram& program, bool tmpl, std::string_view indent) {
  Printer printer(spec, program, tmpl);
  const std::size_t prefix = indent.size() + 14 + 3 + 2;  // "const double t" (or Scalar) " = " ";\n"
  std::size_t n = 0;
  for (std::size_t i = 0; i < program.instructions.size(); ++i) {
    n += prefix + Printer::Digits(i) + printer.InstructionLength(program.instructions[i]);
  }
  for (std::size_t i = 0; i < program.outputs.size(); ++i) {
    n += indent.size() + 10 + Printer::Digits(i) + printer.OperandLength(program.outputs[i], true);  // "out[" i "] = " ";\n"
  }
  return n;
}

void AppendBody(std::string& text, const KernelSpec& spec, const CompactProgram& program, bool tmpl,
                std::string_view indent) {
  Printer printer(spec, program, tmpl);
  std::string_view scalar = tmpl ? "Scalar" : "double";
  Writer out(text);
  if (tmpl) {
    bool uses[4] = {false, false, false, false};
    for (const Instr& in : program.instructions) {
      if (in.op == OpCode::kSin) uses[0] = true;
      if (in.op == OpCode::kCos) uses[1] = true;
      if (in.op == OpCode::kSqrt) uses[2] = true;
      if (in.op == OpCode::kAbs) uses[3] = true;
    }
    const char* names[4] = {"sin", "cos", "sqrt", "abs"};
    for (int i = 0; i < 4; ++i) {
      if (!uses[i]) continue;
      out.Reserve(indent.size() + 32);
      out.Put(indent);
      out.Put("using std::");
      out.Put(names[i]);
      out.Put(";\n");
    }
  }
  std::vector<bool> used(spec.arguments.size(), false);
  auto mark = [&](Code o) {
    if (o != kNone && CodeKind(o) == 1) used[static_cast<std::size_t>(program.inputs[CodeIndex(o)].argument)] = true;
  };
  for (const Instr& in : program.instructions) {
    mark(in.a);
    mark(in.b);
    mark(in.c);
  }
  for (Code o : program.outputs) mark(o);
  for (std::size_t a = 0; a < spec.arguments.size(); ++a) {
    if (used[a]) continue;
    out.Reserve(indent.size() + spec.arguments[a].name.size() + 16);
    out.Put(indent);
    out.Put("(void)");
    out.Put(spec.arguments[a].name);
    out.Put(";\n");
  }
  printer.AngleBatch(out, indent);
  // Each output is stored as soon as it is computed, so that it need not stay
  // live to the end (out must not overlap an input: the signature's contract).
  const std::size_t n = program.instructions.size();
  std::vector<std::uint32_t> stores(program.outputs.size());  // output indices by defining instruction
  auto defined_at = [&](std::uint32_t k) {
    const Code o = program.outputs[k];
    return IsTemporary(o) ? CodeIndex(o) : static_cast<std::uint32_t>(n);  // inputs and constants: at the end
  };
  for (std::uint32_t k = 0; k < stores.size(); ++k) stores[k] = k;
  std::stable_sort(stores.begin(), stores.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return defined_at(a) < defined_at(b); });
  std::size_t next_store = 0;
  auto store_outputs_of = [&](std::size_t i) {
    for (; next_store < stores.size() && defined_at(stores[next_store]) == i; ++next_store) {
      out.Reserve(indent.size() + printer.MaxOperand() + 48);
      out.Put(indent);
      out.Put("out[");
      out.Int(stores[next_store]);
      out.Put("] = ");
      printer.Operand(out, program.outputs[stores[next_store]], true);
      out.Put(";\n");
    }
  };
  const std::size_t line = indent.size() + printer.MaxInstruction() + 48;
  for (std::size_t i = 0; i < n; ++i) {
    out.Reserve(line);
    out.Put(indent);
    out.Put("const ");
    out.Put(scalar);
    out.Put(" t");
    out.Int(i);
    out.Put(" = ");
    printer.Instruction(out, program.instructions[i]);
    out.Put(";\n");
    store_outputs_of(i);
  }
  store_outputs_of(n);
}

void AppendDeclarations(std::string& out, const KernelSpec& spec, const CompactProgram& program) {
  auto it = std::back_inserter(out);
  if (!spec.doc.empty()) {
    AppendComment(out, spec.doc, "");
    out += "//\n";
  }
  out += "// Arguments (element: name):\n";
  for (const KernelArgument& arg : spec.arguments) {
    fmt::format_to(it, "//   {}[{}]{}{}\n", arg.name, arg.symbols.size(), arg.doc.empty() ? "" : ": ", arg.doc);
    for (std::size_t i = 0; i < arg.symbols.size(); ++i) {
      fmt::format_to(it, "//     {}[{}]: {}\n", arg.name, i, ElementName(arg, i));
    }
  }
  fmt::format_to(it, "// Outputs out[{}]:\n", spec.outputs.size());
  for (std::size_t i = 0; i < spec.outputs.size(); ++i) {
    const KernelOutput& o = spec.outputs[i];
    fmt::format_to(it, "//   out[{}] {}{}{}\n", i, o.name, o.doc.empty() ? "" : ": ", o.doc);
  }
  const OpCounts& c = program.ops;
  fmt::format_to(it,
                 "// Cost: {} arithmetic operations ({} add, {} sub, {} mul, {} div, {} neg), {} sin, {} cos, {} sqrt, "
                 "{} abs, {} compare, {} select; {} temporaries.\n",
                 c.total_arithmetic(), c.add, c.sub, c.mul, c.div, c.neg, c.sin, c.cos, c.sqrt, c.abs, c.compare,
                 c.select, program.instructions.size());
  out += "// Unchecked and noexcept: every pointer must hold its Dims size; no allocation.\n";
  out += "// out must not overlap an input: each output is stored as soon as it is computed.\n";
  fmt::format_to(it, "struct {}Dims {{\n", spec.name);
  for (const KernelArgument& arg : spec.arguments) {
    fmt::format_to(it, "  static constexpr int k{} = {};\n", UpperCamel(arg.name), arg.symbols.size());
  }
  fmt::format_to(it, "  static constexpr int kOut = {};\n}};\n\n", spec.outputs.size());
  fmt::format_to(it, "inline constexpr const char* k{}OutputNames[] = {{\n", spec.name);
  for (const KernelOutput& o : spec.outputs) {
    out += "    ";
    AppendJson(out, o.name);  // the same escapes are valid C++
    out += ",\n";
  }
  out += "};\n\n";
}

std::vector<std::string> NamespaceParts(std::string_view ns) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    std::size_t pos = ns.find("::", start);
    parts.emplace_back(ns.substr(start, pos == std::string_view::npos ? pos : pos - start));
    if (pos == std::string_view::npos) return parts;
    start = pos + 2;
  }
}

// The most temporaries live at once (Program::max_live).
int MaxLive(const CompactProgram& p) {
  const std::size_t n = p.instructions.size();
  constexpr std::uint32_t kUnused = 0xffffffffu;
  std::vector<std::uint32_t> last(n, kUnused);
  for (std::size_t i = 0; i < n; ++i)
    for (Code c : {p.instructions[i].a, p.instructions[i].b, p.instructions[i].c})
      if (IsTemporary(c)) last[CodeIndex(c)] = static_cast<std::uint32_t>(i);
  // Outputs are stored as soon as they are computed (AppendBody): only later
  // reads keep a value live.
  std::vector<std::uint32_t> ending(n + 1, 0);  // values whose last read is instruction i
  for (std::size_t i = 0; i < n; ++i)
    if (last[i] != kUnused) ++ending[last[i]];
  int live = 0, most = 0;
  for (std::size_t i = 0; i < n; ++i) {
    live -= static_cast<int>(ending[i]);  // operands read for the last time can share the result's register
    if (last[i] != kUnused) ++live;
    most = std::max(most, live);
  }
  return most;
}

CompactProgram ScheduleCompact(const KernelSpec& spec) {
  Inputs inputs = ValidateInputs(spec);
  std::vector<Expr> roots;
  roots.reserve(spec.outputs.size());
  for (const KernelOutput& o : spec.outputs) roots.push_back(o.value);
  Lowering lowering(spec, std::move(inputs), roots);
  std::vector<Code> outputs;
  outputs.reserve(roots.size());
  for (const Expr& r : roots) outputs.push_back(lowering.Lower(r));
  return lowering.Finish(outputs);
}

Operand ToOperand(const CompactProgram& p, Code c) {
  Operand o;
  if (c == kNone) return o;
  switch (CodeKind(c)) {
    case 0:
      o.kind = Operand::Kind::kTemporary;
      o.index = static_cast<int>(CodeIndex(c));
      break;
    case 1:
      o.kind = Operand::Kind::kInput;
      o.index = p.inputs[CodeIndex(c)].argument;
      o.element = p.inputs[CodeIndex(c)].element;
      break;
    default:
      o.kind = Operand::Kind::kConstant;
      o.value = p.constants[CodeIndex(c)];
  }
  return o;
}

}  // namespace

std::string_view DivisionReasonName(DivisionReason::Kind kind) {
  switch (kind) {
    case DivisionReason::Kind::kBounded: return "bounded";
    case DivisionReason::Kind::kGuarded: return "guarded";
    case DivisionReason::Kind::kConstant: return "constant";
  }
  return "unknown";
}

std::string_view OpCodeName(OpCode op) {
  switch (op) {
    case OpCode::kAdd: return "add";
    case OpCode::kSub: return "sub";
    case OpCode::kMul: return "mul";
    case OpCode::kDiv: return "div";
    case OpCode::kNeg: return "neg";
    case OpCode::kSin: return "sin";
    case OpCode::kCos: return "cos";
    case OpCode::kSqrt: return "sqrt";
    case OpCode::kAbs: return "abs";
    case OpCode::kLess: return "less";
    case OpCode::kSelect: return "select";
  }
  return "unknown";
}

int OperandCount(OpCode op) {
  switch (op) {
    case OpCode::kNeg:
    case OpCode::kSin:
    case OpCode::kCos:
    case OpCode::kSqrt:
    case OpCode::kAbs:
      return 1;
    case OpCode::kSelect:
      return 3;
    default:
      return 2;
  }
}

Program Schedule(const KernelSpec& spec) {
  CompactProgram p = ScheduleCompact(spec);
  Program program;
  program.instructions.reserve(p.instructions.size());
  for (std::size_t i = 0; i < p.instructions.size(); ++i) {
    const Instr& in = p.instructions[i];
    program.instructions.push_back(
        {in.op, {ToOperand(p, in.a), ToOperand(p, in.b), ToOperand(p, in.c)}, static_cast<int>(i)});
  }
  for (Code o : p.outputs) program.outputs.push_back(ToOperand(p, o));
  for (const KernelArgument& arg : spec.arguments) program.argument_sizes.push_back(static_cast<int>(arg.symbols.size()));
  program.divisions = std::move(p.divisions);
  program.ops = p.ops;
  program.temporaries = static_cast<int>(program.instructions.size());
  program.max_live = MaxLive(p);
  return program;
}

std::vector<double> Interpret(const Program& program, std::span<const std::vector<double>> arguments) {
  if (arguments.size() != program.argument_sizes.size()) {
    throw std::invalid_argument(fmt::format("Interpret: expected {} arguments, got {}",
                                            program.argument_sizes.size(), arguments.size()));
  }
  for (std::size_t a = 0; a < arguments.size(); ++a) {
    if (static_cast<int>(arguments[a].size()) != program.argument_sizes[a]) {
      throw std::invalid_argument(fmt::format("Interpret: argument {} expected {} values, got {}", a,
                                              program.argument_sizes[a], arguments[a].size()));
    }
  }
  std::vector<double> t(program.instructions.size());
  auto get = [&](const Operand& o) {
    switch (o.kind) {
      case Operand::Kind::kTemporary: return t[static_cast<std::size_t>(o.index)];
      case Operand::Kind::kInput:
        return arguments[static_cast<std::size_t>(o.index)][static_cast<std::size_t>(o.element)];
      case Operand::Kind::kConstant: return o.value;
    }
    return 0.0;
  };
  for (const Instruction& in : program.instructions) {
    double a = get(in.operands[0]), b = get(in.operands[1]), c = get(in.operands[2]);
    double r = 0.0;
    switch (in.op) {
      case OpCode::kAdd: r = a + b; break;
      case OpCode::kSub: r = a - b; break;
      case OpCode::kMul: r = a * b; break;
      case OpCode::kDiv: r = a / b; break;
      case OpCode::kNeg: r = -a; break;
      case OpCode::kSin: r = std::sin(a); break;
      case OpCode::kCos: r = std::cos(a); break;
      case OpCode::kSqrt: r = std::sqrt(a); break;
      case OpCode::kAbs: r = std::abs(a); break;
      case OpCode::kLess: r = a < b ? 1.0 : 0.0; break;
      case OpCode::kSelect: r = a != 0.0 ? b : c; break;
    }
    t[static_cast<std::size_t>(in.result)] = r;
  }
  std::vector<double> out;
  out.reserve(program.outputs.size());
  for (const Operand& o : program.outputs) out.push_back(get(o));
  return out;
}

EmittedKernel Emit(const KernelSpec& spec, const EmitOptions& options) {
  CompactProgram program = ScheduleCompact(spec);

  // Audit every division before printing anything. One printer serves every
  // denominator, so their shared sub-expressions are printed once, and each
  // distinct text is made and kept once (texts of large DAGs are 8 KiB).
  detail::TextPrinter printer;
  std::vector<std::string> texts;
  std::unordered_map<Expr, std::size_t> text_of;
  auto text = [&](Expr e) {
    auto [it, fresh] = text_of.try_emplace(e, texts.size());
    if (fresh) texts.push_back(printer.Text(e));
    return it->second;
  };
  struct Audit {
    std::size_t factor;  // in texts
    const DivisionReason* reason;
  };
  std::vector<std::vector<Audit>> audits;
  std::vector<std::size_t> denominator_text;
  audits.reserve(program.divisions.size());
  denominator_text.reserve(program.divisions.size());
  for (const Division& d : program.divisions) {
    std::vector<Audit> a;
    denominator_text.push_back(text(d.denominator));
    if (auto it = spec.denominators.find(d.denominator); it != spec.denominators.end()) {
      a.push_back({denominator_text.back(), &it->second});
    } else {
      for (const Expr& f : d.factors) {
        if (f.is_constant()) continue;
        auto jt = spec.denominators.find(f);
        if (jt == spec.denominators.end()) {
          const std::size_t factor = text(f);
          throw std::invalid_argument(fmt::format(
              "Emit({}): division by '{}' is not audited: KernelSpec::denominators has no entry for '{}' "
              "(hint: add a DivisionReason saying why it cannot vanish, or guard it with select)",
              spec.name, texts[denominator_text.back()], texts[factor]));
        }
        a.push_back({text(f), &jt->second});
      }
    }
    audits.push_back(std::move(a));
  }

  EmittedKernel k;
  k.ops = program.ops;
  k.temporaries = static_cast<int>(program.instructions.size());
  k.max_live = MaxLive(program);
  std::string file = SnakeCase(spec.name);
  k.header_name = file + ".h";
  k.source_name = options.header_only_template ? "" : file + ".cc";
  auto parts = NamespaceParts(spec.ns);
  std::string open, close;
  for (const auto& p : parts) open += "namespace " + p + " {\n";
  for (std::size_t i = parts.size(); i-- > 0;) close += "}  // namespace " + parts[i] + "\n";

  // Each file is reserved once at (nearly) its final size, so the text is
  // written in place: no regrowth copies, no banner + body concatenation, and
  // no more memory touched than the text needs.
  std::size_t fixed = 2048 + spec.doc.size() + 2 * spec.name.size() + 2 * spec.ns.size() + spec.generator.size() +
                      spec.regenerate.size() + options.include_prefix.size();
  for (const KernelArgument& arg : spec.arguments) {
    fixed += 96 + 3 * arg.name.size() + arg.doc.size() + 16 * arg.symbols.size();
    for (std::size_t i = 0; i < arg.symbols.size(); ++i) fixed += ElementName(arg, i).size();
  }
  for (const KernelOutput& o : spec.outputs) fixed += 32 + 2 * o.name.size() + o.doc.size();
  std::string& header = k.header;
  header.reserve(fixed + (options.header_only_template ? BodyLength(spec, program, true, "  ") : 0));
  std::size_t header_digest_at = AppendBanner(header, spec);
  const std::size_t header_begin = header.size();
  header += "#pragma once\n\n";
  if (options.header_only_template) header += "#include <cmath>\n\n";
  header += open;
  header += '\n';
  AppendDeclarations(header, spec, program);
  if (options.header_only_template) {
    header += "template <typename Scalar>\ninline ";
    AppendSignature(header, spec, "Scalar");
    header += " {\n";
    AppendBody(header, spec, program, true, "  ");
    header += "}\n";
  } else {
    AppendSignature(header, spec, "double");
    header += ";\n";
  }
  header += '\n';
  header += close;
  const std::uint64_t header_digest = PatchDigest(header, header_digest_at, header_begin);

  char source_digest[16];
  if (!options.header_only_template) {
    std::string& source = k.source;
    source.reserve(2048 + kMathPrologue.size() + 2 * spec.name.size() + 2 * spec.ns.size() + spec.generator.size() + spec.regenerate.size() +
                   options.include_prefix.size() + 32 * spec.arguments.size() + BodyLength(spec, program, false, "  "));
    std::size_t digest_at = AppendBanner(source, spec);
    const std::size_t begin = source.size();
    source += "#include \"";
    source += options.include_prefix;
    source += k.header_name;
    source += "\"\n\n";
    source += kMathPrologue;
    source += open;
    source += '\n';
    AppendSignature(source, spec, "double");
    source += " {\n";
    AppendBody(source, spec, program, false, "  ");
    source += "}\n\n";
    source += close;
    source += "\n#undef BIPEDGEN_MATH\n#undef BIPEDGEN_MEMCPY\n#undef BIPEDGEN_NOINLINE\n#undef BIPEDGEN_RESTRICT\n";
    AppendHex16(source_digest, PatchDigest(source, digest_at, begin));
  }

  // Manifest: fixed key order, two-space indentation.
  std::string& m = k.manifest_json;
  // Reserved from an upper estimate (JSON escapes aside): regrowth would copy
  // and touch twice the memory.
  std::size_t manifest_estimate = 4096 + spec.doc.size();
  for (const KernelArgument& arg : spec.arguments) {
    manifest_estimate += 64 + arg.name.size() + arg.doc.size() + 24 * arg.symbols.size();
    for (const std::string& e : arg.element_names) manifest_estimate += e.size();
  }
  for (const KernelOutput& o : spec.outputs) manifest_estimate += 64 + o.name.size() + o.doc.size();
  for (std::size_t i = 0; i < audits.size(); ++i) {
    manifest_estimate += 96 + texts[denominator_text[i]].size();
    for (const Audit& a : audits[i]) manifest_estimate += 64 + texts[a.factor].size() + a.reason->text.size();
  }
  m.reserve(manifest_estimate + manifest_estimate / 4);
  auto it = std::back_inserter(m);
  m += "{\n  \"kernel\": ";
  AppendJson(m, spec.name);
  m += ",\n  \"namespace\": ";
  AppendJson(m, spec.ns);
  m += ",\n  \"generator\": ";
  AppendJson(m, spec.generator);
  m += ",\n  \"header\": ";
  AppendJson(m, k.header_name);
  m += ",\n  \"source\": ";
  AppendJson(m, k.source_name);
  m += ",\n  \"digest\": {\"header\": \"";
  char hex[16];
  AppendHex16(hex, header_digest);
  m.append(hex, 16);
  m += "\", \"source\": ";
  AppendJson(m, options.header_only_template ? std::string_view() : std::string_view(source_digest, 16));
  m += "},\n";
  m += "  \"arguments\": [";
  for (std::size_t a = 0; a < spec.arguments.size(); ++a) {
    const KernelArgument& arg = spec.arguments[a];
    m += a ? ",\n    " : "\n    ";
    m += "{\"name\": ";
    AppendJson(m, arg.name);
    m += ", \"size\": ";
    AppendInt(m, static_cast<long long>(arg.symbols.size()));
    m += ", \"doc\": ";
    AppendJson(m, arg.doc);
    m += ", \"elements\": [";
    for (std::size_t i = 0; i < arg.symbols.size(); ++i) {
      if (i) m += ", ";
      AppendJson(m, ElementName(arg, i));
    }
    m += "]}";
  }
  m += spec.arguments.empty() ? "],\n" : "\n  ],\n";
  m += "  \"outputs\": [";
  for (std::size_t i = 0; i < spec.outputs.size(); ++i) {
    m += i ? ",\n    " : "\n    ";
    m += "{\"index\": ";
    AppendInt(m, static_cast<long long>(i));
    m += ", \"name\": ";
    AppendJson(m, spec.outputs[i].name);
    m += ", \"doc\": ";
    AppendJson(m, spec.outputs[i].doc);
    m += '}';
  }
  m += "\n  ],\n";
  const OpCounts& c = program.ops;
  fmt::format_to(it,
                 "  \"ops\": {{\"add\": {}, \"sub\": {}, \"mul\": {}, \"div\": {}, \"neg\": {}, \"sin\": {}, "
                 "\"cos\": {}, \"sqrt\": {}, \"abs\": {}, \"compare\": {}, \"select\": {}, \"total_arithmetic\": {}}},\n",
                 c.add, c.sub, c.mul, c.div, c.neg, c.sin, c.cos, c.sqrt, c.abs, c.compare, c.select,
                 c.total_arithmetic());
  m += "  \"temporaries\": ";
  AppendInt(m, static_cast<long long>(program.instructions.size()));
  // The stack a compiler needs beyond its registers is for the values live at
  // once; the frame it gives depends on it (measured: docs/controller.md).
  m += ",\n  \"stack\": {\"max_live_temporaries\": ";
  AppendInt(m, k.max_live);
  m += ", \"max_live_bytes_double\": ";
  AppendInt(m, 8LL * k.max_live);
  m += ", \"max_live_bytes_float\": ";
  AppendInt(m, 4LL * k.max_live);
  m += "}";
  m += ",\n  \"divisions\": [";
  for (std::size_t i = 0; i < program.divisions.size(); ++i) {
    const Division& d = program.divisions[i];
    m += i ? ",\n    " : "\n    ";
    m += "{\"temporary\": \"t";
    AppendInt(m, d.instruction);
    m += "\", \"denominator\": ";
    AppendJson(m, texts[denominator_text[i]]);
    m += ", \"reasons\": [";
    for (std::size_t j = 0; j < audits[i].size(); ++j) {
      const Audit& a = audits[i][j];
      if (j) m += ", ";
      m += "{\"factor\": ";
      AppendJson(m, texts[a.factor]);
      m += ", \"kind\": \"";
      m += DivisionReasonName(a.reason->kind);
      m += "\", \"text\": ";
      AppendJson(m, a.reason->text);
      m += '}';
    }
    m += "]}";
  }
  m += program.divisions.empty() ? "]\n" : "\n  ]\n";
  m += "}\n";
  return k;
}

std::string SnakeCase(std::string_view name) {
  std::string out;
  for (std::size_t i = 0; i < name.size(); ++i) {
    char c = name[i];
    bool upper = c >= 'A' && c <= 'Z';
    if (upper) {
      bool prev_lower = i > 0 && ((name[i - 1] >= 'a' && name[i - 1] <= 'z') || (name[i - 1] >= '0' && name[i - 1] <= '9'));
      bool next_lower = i + 1 < name.size() && name[i + 1] >= 'a' && name[i + 1] <= 'z';
      bool prev_upper = i > 0 && name[i - 1] >= 'A' && name[i - 1] <= 'Z';
      if (i > 0 && (prev_lower || (prev_upper && next_lower))) out += '_';
      out += static_cast<char>(c - 'A' + 'a');
    } else {
      out += c;
    }
  }
  return out;
}

std::string FormatDouble(double v) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof(buf), v);
  std::string s(buf, res.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::uint64_t Fnv1a64(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

}  // namespace bipedgen::symbolic
