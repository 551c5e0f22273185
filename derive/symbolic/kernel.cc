#include "derive/symbolic/kernel.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <unordered_set>

#include <fmt/format.h>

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
class Ranker {
 public:
  explicit Ranker(std::span<const Expr> roots) {
    std::vector<Expr> nodes = TopologicalOrder(roots);
    size_ = nodes.size();
    for (const Expr& e : nodes) edges_ += e.args().size();
    NodeMap<int> height;
    int max_height = 0;
    for (const Expr& e : nodes) {
      int h = 0;
      for (const Expr& a : e.args()) h = std::max(h, height.at(a) + 1);
      height.set(e, h);
      max_height = std::max(max_height, h);
    }
    std::vector<std::vector<Expr>> levels(static_cast<std::size_t>(max_height) + 1);
    for (const Expr& e : nodes) levels[static_cast<std::size_t>(height.at(e))].push_back(e);
    std::uint32_t next = 0;
    for (auto& level : levels) {
      std::vector<Item> items;
      items.reserve(level.size());
      for (const Expr& e : level) {
        Item item{e, {}};
        for (const Expr& a : e.args()) item.kids.push_back(rank_.at(a));
        if (e.kind() == Kind::kAdd || e.kind() == Kind::kMul) std::sort(item.kids.begin(), item.kids.end());
        items.push_back(std::move(item));
      }
      std::sort(items.begin(), items.end(), Less);
      for (const Item& item : items) rank_.set(item.e, next++);
    }
  }

  std::uint32_t rank(Expr e) const { return rank_.at(e); }
  std::size_t size() const { return size_; }
  std::size_t edges() const { return edges_; }

  std::vector<Expr> Sorted(std::span<const Expr> xs) const {
    std::vector<Expr> out(xs.begin(), xs.end());
    std::sort(out.begin(), out.end(), [&](Expr a, Expr b) { return rank(a) < rank(b); });
    return out;
  }

 private:
  struct Item {
    Expr e;
    std::vector<std::uint32_t> kids;
  };

  static bool Less(const Item& a, const Item& b) {
    if (a.e.kind() != b.e.kind()) return a.e.kind() < b.e.kind();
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
      case Kind::kPow:
        if (a.e.exponent() != b.e.exponent()) return a.e.exponent() < b.e.exponent();
        break;
      default:
        break;
    }
    return a.kids < b.kids;
  }

  NodeMap<std::uint32_t> rank_;
  std::size_t size_ = 0;
  std::size_t edges_ = 0;
};

// ------------------------------------------------------------ the builder

bool OperandLess(const Operand& a, const Operand& b) {
  if (a.kind != b.kind) return a.kind > b.kind;  // constants, then inputs, then temporaries
  if (a.index != b.index) return a.index < b.index;
  if (a.element != b.element) return a.element < b.element;
  return std::bit_cast<std::uint64_t>(a.value) < std::bit_cast<std::uint64_t>(b.value);
}

struct InstructionKey {
  OpCode op;
  std::array<Operand, 3> operands;
  bool operator==(const InstructionKey&) const = default;
};

struct InstructionKeyHash {
  std::size_t operator()(const InstructionKey& k) const noexcept {
    std::uint64_t h = static_cast<std::uint64_t>(k.op) * 0x9e3779b97f4a7c15ULL;
    for (const Operand& o : k.operands) {
      h = (h ^ static_cast<std::uint64_t>(o.kind)) * 0x100000001b3ULL;
      h = (h ^ static_cast<std::uint64_t>(static_cast<std::uint32_t>(o.index))) * 0x100000001b3ULL;
      h = (h ^ static_cast<std::uint64_t>(static_cast<std::uint32_t>(o.element))) * 0x100000001b3ULL;
      h = (h ^ std::bit_cast<std::uint64_t>(o.value)) * 0x100000001b3ULL;
    }
    h ^= h >> 30;  // splitmix64 finaliser: the table uses the low bits
    h *= 0xbf58476d1ce4e5b9ULL;
    h ^= h >> 27;
    h *= 0x94d049bb133111ebULL;
    return static_cast<std::size_t>(h ^ (h >> 31));
  }
};

Operand Constant(double v) {
  Operand o;
  o.kind = Operand::Kind::kConstant;
  o.value = v == 0.0 ? 0.0 : v;
  return o;
}

Operand Temporary(int index) {
  Operand o;
  o.kind = Operand::Kind::kTemporary;
  o.index = index;
  return o;
}

class Lowering {
 public:
  Lowering(const KernelSpec& spec, const std::unordered_map<Expr, Operand>& inputs,
           std::span<const Expr> roots)
      : spec_(spec), inputs_(inputs), ranker_(roots) {
    // Upper estimate of the instruction count: one per edge plus power chains.
    std::size_t estimate = ranker_.size() + 2 * ranker_.edges() + 16;
    instructions_.reserve(estimate);
    table_.assign(std::bit_ceil(2 * estimate), -1);
  }

  Operand Lower(Expr root) {
    struct Frame {
      Expr node;
      std::vector<Expr> kids;
      std::size_t next;
    };
    std::vector<Frame> stack;
    if (value_.contains(root)) return value_.at(root);
    stack.push_back({root, ranker_.Sorted(root.args()), 0});
    entered_.set(root, 1);
    while (!stack.empty()) {
      Frame& top = stack.back();
      if (top.next < top.kids.size()) {
        Expr child = top.kids[top.next++];
        if (!entered_.contains(child)) {
          entered_.set(child, 1);
          stack.push_back({child, ranker_.Sorted(child.args()), 0});
        }
        continue;
      }
      Expr done = top.node;
      stack.pop_back();
      value_.set(done, LowerNode(done));
    }
    return value_.at(root);
  }

  std::vector<Instruction>& instructions() { return instructions_; }
  std::unordered_map<int, Division>& divisions() { return divisions_; }

 private:
  // Value numbering through an open-addressing table of instruction indices.
  Operand Emit(OpCode op, Operand a, Operand b = {}, Operand c = {}) {
    if ((op == OpCode::kAdd || op == OpCode::kMul) && OperandLess(b, a)) std::swap(a, b);
    InstructionKey key{op, {a, b, c}};
    std::size_t mask = table_.size() - 1;
    std::size_t slot = InstructionKeyHash{}(key) & mask;
    while (table_[slot] >= 0) {
      const Instruction& in = instructions_[static_cast<std::size_t>(table_[slot])];
      if (in.op == op && in.operands == key.operands) return Temporary(in.result);
      slot = (slot + 1) & mask;
    }
    int index = static_cast<int>(instructions_.size());
    instructions_.push_back({op, {a, b, c}, index});
    table_[slot] = index;
    if (2 * instructions_.size() > table_.size()) Rehash();
    return Temporary(index);
  }

  void Rehash() {
    std::vector<int> table(table_.size() * 2, -1);
    std::size_t mask = table.size() - 1;
    for (const Instruction& in : instructions_) {
      std::size_t slot = InstructionKeyHash{}(InstructionKey{in.op, in.operands}) & mask;
      while (table[slot] >= 0) slot = (slot + 1) & mask;
      table[slot] = in.result;
    }
    table_ = std::move(table);
  }

  Operand Value(Expr e) const { return value_.at(e); }

  // op^n for n >= 1 by repeated squaring, top bit first: x^3 = (x*x)*x.
  Operand PowChain(Operand op, int n) {
    Operand result = op;
    int top = std::bit_width(static_cast<unsigned>(n)) - 1;
    for (int bit = top - 1; bit >= 0; --bit) {
      result = Emit(OpCode::kMul, result, result);
      if ((n >> bit) & 1) result = Emit(OpCode::kMul, result, op);
    }
    return result;
  }

  Operand Divide(Operand numerator, const std::vector<std::pair<Expr, int>>& bases) {
    std::optional<Operand> den;
    Division division{0, Expr(1), {}, {}};
    std::vector<Expr> parts;
    for (const auto& [base, k] : bases) {
      Operand p = PowChain(Value(base), k);
      den = den ? Emit(OpCode::kMul, *den, p) : p;
      division.factors.push_back(base);
      division.powers.push_back(k);
      parts.push_back(pow(base, k));
    }
    division.denominator = Product(parts);
    Operand result = Emit(OpCode::kDiv, numerator, *den);
    if (!divisions_.contains(result.index)) {
      division.instruction = result.index;
      divisions_.emplace(result.index, std::move(division));
    }
    return result;
  }

  // The product node e: its value, its magnitude |c|*rest (for subtraction),
  // or its rest without the coefficient (for a factored coefficient).
  enum class Part { kValue, kMagnitude, kRest };
  Operand LowerProduct(Expr e, Part part) {
    auto args = e.args();
    double c = 1.0;
    if (HasCoefficient(e)) {
      c = args[0].constant_value();
      args = args.subspan(1);
    }
    std::optional<Operand> num;
    std::vector<std::pair<Expr, int>> dens;
    for (const Expr& f : ranker_.Sorted(args)) {
      if (f.kind() == Kind::kPow && f.exponent() < 0) {
        dens.emplace_back(f.args()[0], -f.exponent());
      } else {
        num = num ? Emit(OpCode::kMul, *num, Value(f)) : Value(f);
      }
    }
    double k = part == Part::kValue ? c : part == Part::kMagnitude ? std::abs(c) : 1.0;
    bool negate = k == -1.0;
    if (negate) k = 1.0;
    if (k != 1.0) num = num ? Emit(OpCode::kMul, Constant(k), *num) : Constant(k);
    Operand result;
    if (!dens.empty()) {
      if (!num) {
        num = Constant(negate ? -1.0 : 1.0);
        negate = false;
      }
      result = Divide(*num, dens);
    } else {
      result = *num;
    }
    return negate ? Emit(OpCode::kNeg, result) : result;
  }

  // |term| for a term with negative coefficient (memoised).
  Operand Magnitude(Expr term) {
    if (const Operand* m = magnitude_.find(term)) return *m;
    Operand m = LowerProduct(term, Part::kMagnitude);
    magnitude_.set(term, m);
    return m;
  }

  // Signed parts -> one operand: the first positive part leads, the others are
  // added or subtracted in order; all negative -> negate the first.
  struct Signed {
    bool negative;
    Operand magnitude;
  };
  Operand Accumulate(const std::vector<Signed>& parts, std::optional<double> constant) {
    auto lead = std::find_if(parts.begin(), parts.end(), [](const Signed& p) { return !p.negative; });
    Operand acc;
    std::size_t used = parts.size();
    if (lead != parts.end()) {
      acc = lead->magnitude;
      used = static_cast<std::size_t>(lead - parts.begin());
    } else if (constant && *constant > 0) {
      acc = Constant(*constant);
      constant.reset();
    } else {
      acc = Emit(OpCode::kNeg, parts[0].magnitude);
      used = 0;
    }
    for (std::size_t i = 0; i < parts.size(); ++i) {
      if (i == used) continue;
      acc = Emit(parts[i].negative ? OpCode::kSub : OpCode::kAdd, acc, parts[i].magnitude);
    }
    if (constant) {
      acc = *constant > 0 ? Emit(OpCode::kAdd, acc, Constant(*constant))
                          : Emit(OpCode::kSub, acc, Constant(-*constant));
    }
    return acc;
  }

  // Terms sharing a coefficient magnitude |c| != 1 are summed first and
  // multiplied once: 0.4*a - 0.4*b -> 0.4*(a - b).
  Operand LowerSum(Expr e) {
    std::optional<double> constant;
    std::vector<Expr> terms;
    for (const Expr& a : e.args()) {
      if (a.is_constant()) {
        constant = a.constant_value();
      } else {
        terms.push_back(a);
      }
    }
    terms = ranker_.Sorted(terms);
    auto magnitude_of = [](Expr t) { return HasCoefficient(t) ? std::abs(t.args()[0].constant_value()) : 1.0; };
    std::vector<Signed> parts;
    std::vector<bool> done(terms.size(), false);
    for (std::size_t i = 0; i < terms.size(); ++i) {
      if (done[i]) continue;
      Expr t = terms[i];
      bool negative = HasCoefficient(t) && t.args()[0].constant_value() < 0;
      double m = magnitude_of(t);
      std::vector<std::size_t> group = {i};
      if (m != 1.0) {
        for (std::size_t j = i + 1; j < terms.size(); ++j) {
          if (!done[j] && magnitude_of(terms[j]) == m) group.push_back(j);
        }
      }
      if (group.size() == 1) {
        parts.push_back({negative, negative ? Magnitude(t) : Value(t)});
        continue;
      }
      std::vector<Signed> inner;
      bool any_positive = false;
      for (std::size_t j : group) {
        done[j] = true;
        bool neg = terms[j].args()[0].constant_value() < 0;
        any_positive = any_positive || !neg;
        inner.push_back({neg, LowerProduct(terms[j], Part::kRest)});
      }
      if (!any_positive) {
        for (Signed& p : inner) p.negative = false;
      }
      Operand sum = Accumulate(inner, std::nullopt);
      parts.push_back({!any_positive, Emit(OpCode::kMul, Constant(m), sum)});
    }
    return Accumulate(parts, constant);
  }

  Operand LowerNode(Expr e) {
    auto args = e.args();
    switch (e.kind()) {
      case Kind::kConstant:
        return Constant(e.constant_value());
      case Kind::kSymbol: {
        auto it = inputs_.find(e);
        if (it == inputs_.end()) {
          throw std::invalid_argument(fmt::format(
              "Schedule({}): symbol '{}' is used by an output but is not an element of any argument "
              "(hint: add it to a KernelArgument or substitute it first)",
              spec_.name, e.symbol_name()));
        }
        return it->second;
      }
      case Kind::kAdd:
        return LowerSum(e);
      case Kind::kMul:
        return LowerProduct(e, Part::kValue);
      case Kind::kPow:
        if (e.exponent() > 0) return PowChain(Value(args[0]), e.exponent());
        return Divide(Constant(1.0), {{args[0], -e.exponent()}});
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

  const KernelSpec& spec_;
  const std::unordered_map<Expr, Operand>& inputs_;
  Ranker ranker_;
  NodeMap<Operand> value_;
  NodeMap<Operand> magnitude_;
  NodeMap<std::uint8_t> entered_;
  std::vector<Instruction> instructions_;
  std::unordered_map<int, Division> divisions_;  // by instruction
  std::vector<int> table_;  // open addressing: instruction index or -1
};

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

std::unordered_map<Expr, Operand> ValidateAndMapInputs(const KernelSpec& spec) {
  auto fail = [&](const std::string& what, const std::string& hint) {
    throw std::invalid_argument(fmt::format("KernelSpec '{}': {} (hint: {})", spec.name, what, hint));
  };
  if (!IsIdentifier(spec.name)) fail(fmt::format("name '{}' is not a C++ identifier", spec.name), "use UpperCamel");
  if (!IsQualifiedIdentifier(spec.ns)) fail(fmt::format("namespace '{}' is not a C++ namespace", spec.ns), "e.g. bipedgen::kernels");
  if (spec.outputs.empty()) fail("no outputs", "add at least one KernelOutput");
  std::unordered_map<Expr, Operand> inputs;
  std::unordered_set<std::string> names = {"out"};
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
      Operand o;
      o.kind = Operand::Kind::kInput;
      o.index = static_cast<int>(a);
      o.element = static_cast<int>(i);
      if (!inputs.emplace(s, o).second) {
        fail(fmt::format("symbol '{}' appears twice in the arguments", s.symbol_name()), "each symbol is one element");
      }
    }
  }
  return inputs;
}

std::string ElementName(const KernelArgument& arg, std::size_t i) {
  return arg.element_names.empty() ? std::string(arg.symbols[i].symbol_name()) : arg.element_names[i];
}

// ------------------------------------------------------------ printing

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

std::string JsonString(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          out += fmt::format("\\u{:04x}", static_cast<unsigned>(static_cast<unsigned char>(c)));
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string CString(std::string_view s) { return JsonString(s); }  // same escapes are valid C++

// Each line of text prefixed by `indent` "// ".
std::string Comment(std::string_view text, std::string_view indent) {
  std::string out;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    out += fmt::format("{}//{}{}\n", indent, line.empty() ? "" : " ", line);
    start = end + 1;
  }
  return out;
}

class Printer {
 public:
  Printer(const KernelSpec& spec, bool tmpl) : spec_(spec), tmpl_(tmpl) {}

  std::string OperandText(const Operand& o, bool first) const {
    switch (o.kind) {
      case Operand::Kind::kTemporary:
        return fmt::format("t{}", o.index);
      case Operand::Kind::kInput:
        return fmt::format("{}[{}]", spec_.arguments[static_cast<std::size_t>(o.index)].name, o.element);
      case Operand::Kind::kConstant:
        if (tmpl_) return fmt::format("Scalar({})", FormatDouble(o.value));
        if (o.value < 0 && !first) return fmt::format("({})", FormatDouble(o.value));
        return FormatDouble(o.value);
    }
    return {};
  }

  std::string InstructionText(const Instruction& in) const {
    auto a = [&](int i, bool first = false) { return OperandText(in.operands[static_cast<std::size_t>(i)], first); };
    std::string fn = tmpl_ ? "" : "std::";
    std::string one = tmpl_ ? "Scalar(1)" : "1.0";
    std::string zero = tmpl_ ? "Scalar(0)" : "0.0";
    switch (in.op) {
      case OpCode::kAdd: return a(0, true) + " + " + a(1);
      case OpCode::kSub: return a(0, true) + " - " + a(1);
      case OpCode::kMul: return a(0, true) + " * " + a(1);
      case OpCode::kDiv: return a(0, true) + " / " + a(1);
      case OpCode::kNeg: return "-" + a(0);
      case OpCode::kSin: return fn + "sin(" + a(0, true) + ")";
      case OpCode::kCos: return fn + "cos(" + a(0, true) + ")";
      case OpCode::kSqrt: return fn + "sqrt(" + a(0, true) + ")";
      case OpCode::kAbs: return fn + "abs(" + a(0, true) + ")";
      case OpCode::kLess: return "(" + a(0, true) + " < " + a(1) + ") ? " + one + " : " + zero;
      case OpCode::kSelect: return "(" + a(0, true) + " != " + zero + ") ? " + a(1, true) + " : " + a(2, true);
    }
    return {};
  }

 private:
  const KernelSpec& spec_;
  bool tmpl_;
};

std::string Banner(const KernelSpec& spec, std::string_view body) {
  std::string regenerate = spec.regenerate.empty() ? spec.generator : spec.regenerate;
  return fmt::format("// Generated by {}. Do not edit. Regenerate: {}\n// Digest: fnv1a64:{:016x}\n",
                     spec.generator, regenerate, Fnv1a64(body));
}

std::string Signature(const KernelSpec& spec, std::string_view scalar) {
  std::string params;
  for (const KernelArgument& arg : spec.arguments) params += fmt::format("const {}* {}, ", scalar, arg.name);
  return fmt::format("void {}({}{}* out) noexcept", spec.name, params, scalar);
}

std::string Body(const KernelSpec& spec, const Program& program, bool tmpl, std::string_view indent) {
  Printer printer(spec, tmpl);
  std::string scalar = tmpl ? "Scalar" : "double";
  std::string out;
  if (tmpl) {
    bool uses[4] = {false, false, false, false};
    for (const auto& in : program.instructions) {
      if (in.op == OpCode::kSin) uses[0] = true;
      if (in.op == OpCode::kCos) uses[1] = true;
      if (in.op == OpCode::kSqrt) uses[2] = true;
      if (in.op == OpCode::kAbs) uses[3] = true;
    }
    const char* names[4] = {"sin", "cos", "sqrt", "abs"};
    for (int i = 0; i < 4; ++i) {
      if (uses[i]) out += fmt::format("{}using std::{};\n", indent, names[i]);
    }
  }
  std::vector<bool> used(spec.arguments.size(), false);
  auto mark = [&](const Operand& o) {
    if (o.kind == Operand::Kind::kInput) used[static_cast<std::size_t>(o.index)] = true;
  };
  for (const auto& in : program.instructions) {
    for (int i = 0; i < OperandCount(in.op); ++i) mark(in.operands[static_cast<std::size_t>(i)]);
  }
  for (const auto& o : program.outputs) mark(o);
  for (std::size_t a = 0; a < spec.arguments.size(); ++a) {
    if (!used[a]) out += fmt::format("{}(void){};\n", indent, spec.arguments[a].name);
  }
  for (const auto& in : program.instructions) {
    out += fmt::format("{}const {} t{} = {};\n", indent, scalar, in.result, printer.InstructionText(in));
  }
  for (std::size_t i = 0; i < program.outputs.size(); ++i) {
    out += fmt::format("{}out[{}] = {};\n", indent, i, printer.OperandText(program.outputs[i], true));
  }
  return out;
}

std::string Declarations(const KernelSpec& spec, const Program& program) {
  std::string out;
  if (!spec.doc.empty()) out += Comment(spec.doc, "");
  if (!spec.doc.empty()) out += "//\n";
  out += "// Arguments (element: name):\n";
  for (const KernelArgument& arg : spec.arguments) {
    out += fmt::format("//   {}[{}]{}{}\n", arg.name, arg.symbols.size(), arg.doc.empty() ? "" : ": ", arg.doc);
    for (std::size_t i = 0; i < arg.symbols.size(); ++i) {
      out += fmt::format("//     {}[{}]: {}\n", arg.name, i, ElementName(arg, i));
    }
  }
  out += fmt::format("// Outputs out[{}]:\n", spec.outputs.size());
  for (std::size_t i = 0; i < spec.outputs.size(); ++i) {
    const KernelOutput& o = spec.outputs[i];
    out += fmt::format("//   out[{}] {}{}{}\n", i, o.name, o.doc.empty() ? "" : ": ", o.doc);
  }
  out += fmt::format(
      "// Cost: {} arithmetic operations ({} add, {} sub, {} mul, {} div, {} neg), {} sin, {} cos, {} sqrt, {} abs, "
      "{} compare, {} select; {} temporaries.\n",
      program.ops.total_arithmetic(), program.ops.add, program.ops.sub, program.ops.mul, program.ops.div,
      program.ops.neg, program.ops.sin, program.ops.cos, program.ops.sqrt, program.ops.abs, program.ops.compare,
      program.ops.select, program.temporaries);
  out += "// Unchecked and noexcept: every pointer must hold its Dims size; no allocation.\n";
  out += fmt::format("struct {}Dims {{\n", spec.name);
  for (const KernelArgument& arg : spec.arguments) {
    out += fmt::format("  static constexpr int k{} = {};\n", UpperCamel(arg.name), arg.symbols.size());
  }
  out += fmt::format("  static constexpr int kOut = {};\n}};\n\n", spec.outputs.size());
  out += fmt::format("inline constexpr const char* k{}OutputNames[] = {{\n", spec.name);
  for (const KernelOutput& o : spec.outputs) out += fmt::format("    {},\n", CString(o.name));
  out += "};\n\n";
  return out;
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
  auto inputs = ValidateAndMapInputs(spec);
  std::vector<Expr> roots;
  for (const KernelOutput& o : spec.outputs) roots.push_back(o.value);
  Lowering lowering(spec, inputs, roots);
  std::vector<Operand> outputs;
  for (const Expr& r : roots) outputs.push_back(lowering.Lower(r));

  // Dead-code removal (values lowered but only used through their magnitude
  // or a fused division), then renumbering in program order.
  auto& all = lowering.instructions();
  std::vector<char> live(all.size(), 0);
  auto mark = [&](const Operand& o) {
    if (o.kind == Operand::Kind::kTemporary) live[static_cast<std::size_t>(o.index)] = 1;
  };
  for (const Operand& o : outputs) mark(o);
  for (std::size_t i = all.size(); i-- > 0;) {
    if (!live[i]) continue;
    for (int k = 0; k < OperandCount(all[i].op); ++k) mark(all[i].operands[static_cast<std::size_t>(k)]);
  }
  std::vector<int> renumber(all.size(), -1);
  Program program;
  program.instructions.reserve(all.size());
  for (const KernelArgument& arg : spec.arguments) program.argument_sizes.push_back(static_cast<int>(arg.symbols.size()));
  auto remap = [&](Operand o) {
    if (o.kind == Operand::Kind::kTemporary) o.index = renumber[static_cast<std::size_t>(o.index)];
    return o;
  };
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (!live[i]) continue;
    Instruction in = all[i];
    for (int k = 0; k < OperandCount(in.op); ++k) {
      in.operands[static_cast<std::size_t>(k)] = remap(in.operands[static_cast<std::size_t>(k)]);
    }
    for (int k = OperandCount(in.op); k < 3; ++k) in.operands[static_cast<std::size_t>(k)] = Operand{};
    in.result = static_cast<int>(program.instructions.size());
    renumber[i] = in.result;
    if (auto d = lowering.divisions().find(static_cast<int>(i)); d != lowering.divisions().end()) {
      Division division = d->second;
      division.instruction = in.result;
      program.divisions.push_back(std::move(division));
    }
    CountOp(in.op, program.ops);
    program.instructions.push_back(in);
  }
  for (const Operand& o : outputs) program.outputs.push_back(remap(o));
  program.temporaries = static_cast<int>(program.instructions.size());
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
  Program program = Schedule(spec);

  // Audit every division before printing anything.
  struct Audit {
    std::string factor;
    const DivisionReason* reason;
  };
  std::vector<std::vector<Audit>> audits;
  for (const Division& d : program.divisions) {
    std::vector<Audit> a;
    if (auto it = spec.denominators.find(d.denominator); it != spec.denominators.end()) {
      a.push_back({d.denominator.ToString(), &it->second});
    } else {
      for (const Expr& f : d.factors) {
        if (f.is_constant()) continue;
        auto jt = spec.denominators.find(f);
        if (jt == spec.denominators.end()) {
          throw std::invalid_argument(fmt::format(
              "Emit({}): division by '{}' is not audited: KernelSpec::denominators has no entry for '{}' "
              "(hint: add a DivisionReason saying why it cannot vanish, or guard it with select)",
              spec.name, d.denominator.ToString(), f.ToString()));
        }
        a.push_back({f.ToString(), &jt->second});
      }
    }
    audits.push_back(std::move(a));
  }

  EmittedKernel k;
  k.ops = program.ops;
  k.temporaries = program.temporaries;
  std::string file = SnakeCase(spec.name);
  k.header_name = file + ".h";
  k.source_name = options.header_only_template ? "" : file + ".cc";
  auto parts = NamespaceParts(spec.ns);
  std::string open, close;
  for (const auto& p : parts) open += fmt::format("namespace {} {{\n", p);
  for (std::size_t i = parts.size(); i-- > 0;) close += fmt::format("}}  // namespace {}\n", parts[i]);

  std::string header_body = "#pragma once\n\n";
  if (options.header_only_template) header_body += "#include <cmath>\n\n";
  header_body += open + "\n" + Declarations(spec, program);
  if (options.header_only_template) {
    header_body += "template <typename Scalar>\ninline " + Signature(spec, "Scalar") + " {\n" +
                   Body(spec, program, true, "  ") + "}\n";
  } else {
    header_body += Signature(spec, "double") + ";\n";
  }
  header_body += "\n" + close;
  k.header = Banner(spec, header_body) + header_body;

  std::string source_digest;
  if (!options.header_only_template) {
    std::string body = fmt::format("#include \"{}{}\"\n\n#include <cmath>\n\n", options.include_prefix, k.header_name);
    body += open + "\n" + Signature(spec, "double") + " {\n" + Body(spec, program, false, "  ") + "}\n\n" + close;
    k.source = Banner(spec, body) + body;
    source_digest = fmt::format("{:016x}", Fnv1a64(body));
  }

  // Manifest: fixed key order, two-space indentation.
  std::string m = "{\n";
  m += fmt::format("  \"kernel\": {},\n", JsonString(spec.name));
  m += fmt::format("  \"namespace\": {},\n", JsonString(spec.ns));
  m += fmt::format("  \"generator\": {},\n", JsonString(spec.generator));
  m += fmt::format("  \"header\": {},\n", JsonString(k.header_name));
  m += fmt::format("  \"source\": {},\n", JsonString(k.source_name));
  m += fmt::format("  \"digest\": {{\"header\": \"{:016x}\", \"source\": {}}},\n", Fnv1a64(header_body),
                   JsonString(source_digest));
  m += "  \"arguments\": [";
  for (std::size_t a = 0; a < spec.arguments.size(); ++a) {
    const KernelArgument& arg = spec.arguments[a];
    m += a ? ",\n    " : "\n    ";
    m += fmt::format("{{\"name\": {}, \"size\": {}, \"doc\": {}, \"elements\": [", JsonString(arg.name),
                     arg.symbols.size(), JsonString(arg.doc));
    for (std::size_t i = 0; i < arg.symbols.size(); ++i) m += (i ? ", " : "") + JsonString(ElementName(arg, i));
    m += "]}";
  }
  m += spec.arguments.empty() ? "],\n" : "\n  ],\n";
  m += "  \"outputs\": [";
  for (std::size_t i = 0; i < spec.outputs.size(); ++i) {
    m += i ? ",\n    " : "\n    ";
    m += fmt::format("{{\"index\": {}, \"name\": {}, \"doc\": {}}}", i, JsonString(spec.outputs[i].name),
                     JsonString(spec.outputs[i].doc));
  }
  m += "\n  ],\n";
  const OpCounts& c = program.ops;
  m += fmt::format(
      "  \"ops\": {{\"add\": {}, \"sub\": {}, \"mul\": {}, \"div\": {}, \"neg\": {}, \"sin\": {}, \"cos\": {}, "
      "\"sqrt\": {}, \"abs\": {}, \"compare\": {}, \"select\": {}, \"total_arithmetic\": {}}},\n",
      c.add, c.sub, c.mul, c.div, c.neg, c.sin, c.cos, c.sqrt, c.abs, c.compare, c.select, c.total_arithmetic());
  m += fmt::format("  \"temporaries\": {},\n", program.temporaries);
  m += "  \"divisions\": [";
  for (std::size_t i = 0; i < program.divisions.size(); ++i) {
    const Division& d = program.divisions[i];
    m += i ? ",\n    " : "\n    ";
    m += fmt::format("{{\"temporary\": \"t{}\", \"denominator\": {}, \"reasons\": [", d.instruction,
                     JsonString(d.denominator.ToString()));
    for (std::size_t j = 0; j < audits[i].size(); ++j) {
      const Audit& a = audits[i][j];
      m += fmt::format("{}{{\"factor\": {}, \"kind\": \"{}\", \"text\": {}}}", j ? ", " : "", JsonString(a.factor),
                       DivisionReasonName(a.reason->kind), JsonString(a.reason->text));
    }
    m += "]}";
  }
  m += program.divisions.empty() ? "]\n" : "\n  ]\n";
  m += "}\n";
  k.manifest_json = std::move(m);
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
