// The C++ printer of scheduled kernels (kernel_printer.h).
#include <bipedgen/derive/symbolic/kernel_printer.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <iterator>

#include <fmt/format.h>

#include <bipedgen/derive/symbolic/kernel_writer.h>

namespace bipedgen::symbolic::internal {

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

class Printer {
 public:
  Printer(const KernelSpec& spec, const CompactProgram& program, bool tmpl)
      : spec_(spec),
        program_(program),
        tmpl_(tmpl),
        scalar_(tmpl ? "Scalar" : ScalarName(spec.scalar)),
        one_(tmpl ? "Scalar(1)" : spec.scalar == ScalarType::kFloat ? "1.0f" : "1.0"),
        zero_(tmpl ? "Scalar(0)" : spec.scalar == ScalarType::kFloat ? "0.0f" : "0.0") {
    constant_text_.reserve(program.constants.size());
    for (double v : program.constants) {
      // The template's Scalar(text) converts the double text.
      constant_text_.push_back(FormatLiteral(v, tmpl ? ScalarType::kDouble : spec.scalar));
      max_operand_ = std::max(max_operand_, constant_text_.back().size() + 10);
    }
    for (const KernelArgument& arg : spec.arguments) max_operand_ = std::max(max_operand_, arg.name.size() + 12);
    if (tmpl_) return;
    // The inputs whose sine or cosine is taken, in order of first use: the
    // source computes them together (MathPrologue).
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
      out.Put("const ");
      out.Put(scalar_);
      out.Put(" bipedgen_angle[");
      out.Int(angles_.size());
      out.Put("] = {");
      for (std::size_t i = 0; i < angles_.size(); ++i) {
        if (i > 0) out.Put(", ");
        Operand(out, angles_[i], true);
      }
      out.Put("};\n");
    }
    out.Put(indent);
    out.Put(scalar_);
    out.Put(" bipedgen_sin[");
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
    const std::size_t one = one_.size(), zero = zero_.size();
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
    const std::string_view one = one_, zero = zero_;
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
  std::string_view scalar_;      // "double", "float" or "Scalar"
  std::string_view one_, zero_;  // what a comparison gives
  std::vector<std::string> constant_text_;
  std::size_t max_operand_ = 24;  // "t" and 20 digits, with room
  std::vector<int> angle_slot_;   // per input: its slot in the batch, or -1
  std::vector<Code> angles_;      // the batch's inputs
  std::string_view in_place_;     // the argument the batch reads in place, or empty
};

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

std::uint64_t PatchDigest(std::string& out, std::size_t digest_at, RunningDigest& digest) {
  digest.CatchUp(out);
  AppendHex16(out.data() + digest_at, digest.value());
  return digest.value();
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
    n += prefix + Digits(i) + printer.InstructionLength(program.instructions[i]);
  }
  for (std::size_t i = 0; i < program.outputs.size(); ++i) {
    n += indent.size() + 10 + Digits(i) + printer.OperandLength(program.outputs[i], true);  // "out[" i "] = " ";\n"
  }
  return n;
}

void AppendBody(std::string& text, const KernelSpec& spec, const CompactProgram& program, bool tmpl,
                std::string_view indent, RunningDigest* digest) {
  Printer printer(spec, program, tmpl);
  const std::string_view scalar = tmpl ? std::string_view("Scalar") : ScalarName(spec.scalar);
  Writer out(text, digest);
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


}  // namespace bipedgen::symbolic::internal
