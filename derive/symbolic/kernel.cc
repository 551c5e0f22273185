#include <bipedgen/derive/symbolic/kernel.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <unordered_map>

#include <fmt/format.h>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <bipedgen/derive/symbolic/kernel_printer.h>
#include <bipedgen/derive/symbolic/kernel_program.h>
#include <bipedgen/derive/symbolic/kernel_writer.h>
#include <bipedgen/derive/symbolic/number.h>
#include <bipedgen/derive/symbolic/print.h>

namespace bipedgen::symbolic {

// The emitter is written in the scheduler's and printer's terms.
using namespace internal;  // NOLINT(google-build-using-namespace)

std::string_view DivisionReasonName(DivisionReason::Kind kind) {
  switch (kind) {
    case DivisionReason::Kind::kBounded: return "bounded";
    case DivisionReason::Kind::kGuarded: return "guarded";
    case DivisionReason::Kind::kConstant: return "constant";
  }
  return "unknown";
}

std::string_view ScalarName(ScalarType scalar) {
  return scalar == ScalarType::kFloat ? "float" : "double";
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
  ReserveText(header, fixed + (options.header_only_template ? BodyLength(spec, program, true, "  ") : 0));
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
    AppendSignature(header, spec, ScalarName(spec.scalar));
    header += ";\n";
    if (options.batch) {
      header += '\n';
      AppendBatchDeclaration(header, spec);
    }
  }
  header += '\n';
  header += close;
  const std::uint64_t header_digest = PatchDigest(header, header_digest_at, header_begin);

  char source_digest[16];
  if (!options.header_only_template) {
    std::string& source = k.source;
    ReserveText(source, 2048 + 2 * spec.name.size() + 2 * spec.ns.size() + spec.generator.size() +
                            spec.regenerate.size() + options.include_prefix.size() + 32 * spec.arguments.size() +
                            BodyLength(spec, program, false, "  ") +
                            (options.batch ? BatchSourceLength(spec, program) : 0));
    std::size_t digest_at = AppendBanner(source, spec);
    RunningDigest digest(source.size());  // fed by the printers as they write
    source += "#include \"";
    source += options.include_prefix;
    source += k.header_name;
    source += "\"\n#include \"";
    source += options.include_prefix;
    source += kKernelMathHeaderName;
    source += "\"\n\n";
    source += open;
    source += '\n';
    AppendSignature(source, spec, ScalarName(spec.scalar));
    source += " {\n";
    AppendBody(source, spec, program, false, "  ", &digest);
    source += "}\n\n";
    if (options.batch) {
      AppendBatchSource(source, spec, program, &digest);
      source += '\n';
    }
    source += close;
    AppendHex16(source_digest, PatchDigest(source, digest_at, digest));
  }

  // Manifest: fixed key order, two-space indentation.
  std::string& m = k.manifest_json;
  // The template's Scalar is the caller's: "template", with both figures.
  const std::string_view header_scalar =
      options.header_only_template ? std::string_view("template") : ScalarName(spec.scalar);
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
  ReserveText(m, manifest_estimate + manifest_estimate / 4);
  auto it = std::back_inserter(m);
  m += "{\n  \"kernel\": ";
  AppendJson(m, spec.name);
  m += ",\n  \"namespace\": ";
  AppendJson(m, spec.ns);
  // The manifest describes the files beside it: their scalar type, and the
  // stack figure in that type's bytes.
  m += ",\n  \"scalar\": ";
  AppendJson(m, header_scalar);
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
  for (const ScalarType t : {ScalarType::kDouble, ScalarType::kFloat}) {
    if (!options.header_only_template && t != spec.scalar) continue;
    m += ", \"max_live_bytes_";
    m += ScalarName(t);
    m += "\": ";
    AppendInt(m, (t == ScalarType::kFloat ? 4LL : 8LL) * k.max_live);
  }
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

void KeepLargeBuffersMapped() noexcept {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 8 << 20);
  mallopt(M_TRIM_THRESHOLD, 16 << 20);
#endif
}

std::string KernelMathHeader(std::string_view generator, std::string_view regenerate, ScalarType scalar) {
  KernelSpec banner;
  banner.generator = std::string(generator);
  banner.regenerate = std::string(regenerate);
  std::string h;
  const std::string math = MathPrologue(scalar);
  const std::string batch = BatchPrologue(scalar);
  h.reserve(1024 + math.size() + batch.size() + generator.size() + regenerate.size());
  const std::size_t digest_at = AppendBanner(h, banner);
  const std::size_t begin = h.size();
  if (scalar == ScalarType::kFloat) {
    h += "// The float kernels' math, included by every kernel source of this folder\n"
         "// (not by the kernels' headers): BIPEDGEN_MATH(fn) (gcc's and clang's float\n"
         "// built-ins, std:: elsewhere), bipedgen_kernel_sincos<N> (the input angles'\n"
         "// sines and cosines: the C library's sinf, cosf) and, for the batch entry\n"
         "// points, the 4-lane float vector type, its helpers and\n"
         "// bipedgen_kernel_vsincos<K>, the same sinf and cosf lane by lane. Internal\n"
         "// linkage throughout: each source has its own copy. noexcept, no allocation,\n"
         "// no state.\n"
         "#pragma once\n\n";
  } else {
    h += "// The kernels' math, included by every kernel source of this folder (not by\n"
         "// the kernels' headers): BIPEDGEN_MATH(fn) (gcc's and clang's built-ins, std::\n"
         "// elsewhere), bipedgen_kernel_sincos<N> (the input angles' sines and cosines,\n"
         "// fdlibm's method) and, for the batch entry points, the 4-lane vector type,\n"
         "// its helpers and bipedgen_kernel_vsincos<K>, the same sines and cosines bit\n"
         "// for bit in vector lanes. Internal linkage throughout: each source has its\n"
         "// own copy. noexcept, no allocation, no state.\n"
         "#pragma once\n\n";
  }
  h += math;
  h += batch;
  PatchDigest(h, digest_at, begin);
  return h;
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

float RoundedFloat(std::int64_t num, std::int64_t den) {
  if (den <= 0) throw std::invalid_argument("RoundedFloat: the denominator must be positive");
  if (num == 0) return 0.0f;
  __extension__ typedef unsigned __int128 U128;
  const std::uint64_t p = num < 0 ? 0 - static_cast<std::uint64_t>(num) : static_cast<std::uint64_t>(num);
  const auto q = static_cast<std::uint64_t>(den);
  // Q = floor(p 2^s / q) with 2^23 <= Q < 2^24 (float's 24-bit significand),
  // r the remainder; p 2^s < 2^24 q < 2^88 fits in 128 bits.
  int s = 23 - (std::bit_width(p) - std::bit_width(q));
  U128 quotient = 0, remainder = 0, divisor = 0;
  for (;; ++s) {
    const U128 dividend = s >= 0 ? U128{p} << s : U128{p};
    divisor = s >= 0 ? U128{q} : U128{q} << -s;
    quotient = dividend / divisor;
    remainder = dividend % divisor;
    if (quotient >= (U128{1} << 23)) break;
  }
  // To nearest, ties to even (Q + 1 = 2^24 is still exact in a float).
  if (2 * remainder > divisor || (2 * remainder == divisor && (quotient & 1) != 0)) ++quotient;
  const float magnitude = std::ldexp(static_cast<float>(static_cast<std::uint64_t>(quotient)), -s);
  return num < 0 ? -magnitude : magnitude;
}

float FloatOf(double v) {
  const Number n = FromDouble(v);
  return n.rational ? RoundedFloat(n.num, n.den) : static_cast<float>(v);  // the conversion rounds to nearest
}

std::string FormatFloat(float v) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof(buf), v);
  std::string s(buf, res.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  s += 'f';
  return s;
}

std::string FormatLiteral(double v, ScalarType scalar) {
  if (scalar == ScalarType::kDouble) return FormatDouble(v);
  const float f = FloatOf(v);
  // A literal that is not the constant's magnitude at all would change the
  // kernel's meaning, not its precision.
  if (!std::isfinite(f) || (f == 0.0f && v != 0.0))
    throw std::invalid_argument(fmt::format("Emit: the constant {} has no float near it (it rounds to {}) "
                                            "(hint: emit this kernel in double)",
                                            FormatDouble(v), f));
  return FormatFloat(f);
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
