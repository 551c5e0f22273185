// Scheduling a kernel: structural ranks of the DAG, then lowering to
// instructions with common sub-expressions shared, divisions collected.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <iterator>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include <fmt/format.h>

#include <bipedgen/derive/symbolic/kernel_program.h>
#include <bipedgen/derive/symbolic/kernel_rank.h>
#include <bipedgen/derive/symbolic/prefault.h>
#include <bipedgen/derive/symbolic/small_vec.h>
#include <bipedgen/derive/symbolic/traversal.h>

namespace bipedgen::symbolic::internal {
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
    first_sum_.assign(n, kNoSum);
    last_sum_.assign(n, kNoSum);
    next_sum_.assign(n, kNoSum);
    for (std::uint32_t r = 0; r < n; ++r) {
      if (ranker_.node(r).kind() != Kind::kMul) continue;
      for (std::uint32_t f : ranker_.kids(r)) {
        const Expr x = ranker_.node(f);
        if (x.kind() == Kind::kPow && x.exponent() < 0 && divisors_[f] < 2) ++divisors_[f];
      }
    }
    // About two instructions a node; the table grows when 3/4 full. Both are
    // written through soon after: their pages are mapped in at once.
    instructions_.reserve(3 * ranker_.size() + 16);
    detail::PrefaultPages(instructions_.data(), instructions_.capacity() * sizeof(Instr));
    const std::size_t table_size = std::bit_ceil(4 * ranker_.size() + 16);
    table_.reserve(table_size);
    detail::PrefaultPages(table_.data(), table_size * sizeof(std::int32_t));
    table_.assign(table_size, -1);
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
    AddSumOfFirstKid(kids[0], r);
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

  // Appends sum r to the lowered sums whose first term is kid.
  void AddSumOfFirstKid(std::uint32_t kid, std::uint32_t r) {
    if (last_sum_[kid] == kNoSum) {
      first_sum_[kid] = r;
    } else {
      next_sum_[last_sum_[kid]] = r;
    }
    last_sum_[kid] = r;
  }

  // The lowered sum with the most terms, all of them terms of sum r (kNoSum if
  // none). Candidates are found by their first (lowest-rank) term, one of r's.
  std::uint32_t LargestLoweredPart(std::uint32_t r) const {
    const auto kids = ranker_.kids(r);
    std::uint32_t best = kNoSum;
    std::size_t best_size = 1;
    for (std::uint32_t k : kids) {
      for (std::uint32_t candidate = first_sum_[k]; candidate != kNoSum; candidate = next_sum_[candidate]) {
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
  // The lowered sums each node is the first term of, in order: a list by rank
  // from first_sum_ through next_sum_ (by the sum's rank), ending at last_sum_.
  std::vector<std::uint32_t> first_sum_, last_sum_, next_sum_;
  std::vector<std::uint8_t> entered_;
  std::vector<Frame> stack_;
  std::vector<Instr> instructions_;
  std::vector<Division> divisions_;  // by increasing instruction
  std::vector<std::int32_t> table_;  // open addressing: instruction index or -1
  std::vector<double> constants_;
  std::vector<std::int32_t> constant_table_;
};

}  // namespace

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

}  // namespace bipedgen::symbolic::internal
