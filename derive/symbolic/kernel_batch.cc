// The batch entry point of a scheduled kernel (kernel_printer.h): the same
// instructions, printed over GCC vector types of 4 doubles so that one
// statement evaluates 4 samples. Lane j of every vector operation is the
// scalar operation on sample j (+ - * / and sqrt are IEEE, correctly
// rounded; comparisons and selects are masks), so each sample's result is
// the per-sample kernel's bit for bit, as long as neither is compiled with
// FMA contraction (x86-64's baseline has no FMA; the AVX2 clone is built
// without it).
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include <bipedgen/derive/symbolic/kernel_printer.h>
#include <bipedgen/derive/symbolic/kernel_writer.h>

namespace bipedgen::symbolic::internal {

namespace {

// The second part of the kernels' header (kernel_math.h, KernelMathHeader
// in kernel.cc): the batch kernels' vector helpers and the vector sine and
// cosine. Macros, not functions, where a vector is passed: a function taking
// a 32-byte vector changes the ABI between the SSE2 and AVX2 clones
// (-Wpsabi); __extension__ keeps -Wpedantic quiet about GNU statement
// expressions. The vector sine and cosine takes pointers and is always
// inlined, so each clone has its own copy in its instruction set.
constexpr std::string_view kBatchHead = R"(
#if defined(__GNUC__) && !defined(BIPEDGEN_KERNEL_SCALAR_BATCH)
#define BIPEDGEN_BATCH_SIMD 1
namespace {
// The mask type from a comparison (64-bit lanes for double, 32-bit for float).
)";
constexpr std::string_view kBatchVectorDouble = R"(typedef double bipedgen_v __attribute__((vector_size(4 * sizeof(double))));
)";
constexpr std::string_view kBatchVectorFloat = R"(typedef float bipedgen_v __attribute__((vector_size(4 * sizeof(float))));
)";
constexpr std::string_view kBatchMacros = R"(typedef decltype(bipedgen_v{} < bipedgen_v{}) bipedgen_m;
}  // namespace
#define BIPEDGEN_LOAD(v, p) BIPEDGEN_MEMCPY(&(v), (p), sizeof(bipedgen_v))
#define BIPEDGEN_SPLAT(x) (bipedgen_v{(x), (x), (x), (x)})
#define BIPEDGEN_LESS(a, b) ((bipedgen_v)((bipedgen_m)((a) < (b)) & (bipedgen_m)BIPEDGEN_SPLAT(1.0)))
#define BIPEDGEN_SELECT(c, a, b)                                      \
  __extension__({                                                     \
    const bipedgen_m bipedgen_k = (bipedgen_m)((c) != BIPEDGEN_SPLAT(0.0));\
    (bipedgen_v)(((bipedgen_m)(a) & bipedgen_k) | ((bipedgen_m)(b) & ~bipedgen_k)); \
  })
#define BIPEDGEN_LANEWISE(fn, x)                                               \
  __extension__({                                                              \
    bipedgen_v bipedgen_r = (x);                                               \
    for (int bipedgen_j = 0; bipedgen_j < 4; ++bipedgen_j)                     \
      bipedgen_r[bipedgen_j] = BIPEDGEN_MATH(fn)(bipedgen_r[bipedgen_j]);      \
    bipedgen_r;                                                                \
  })
// x86-64: an AVX2 clone (4 lanes a register, no FMA) beside the baseline's,
// chosen at load time; elsewhere the generic vectors the target has.
#if defined(__x86_64__) && defined(__ELF__) && !defined(__clang__)
#define BIPEDGEN_BATCH_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define BIPEDGEN_BATCH_CLONES
#endif
namespace {

#if defined(BIPEDGEN_SINCOS_LIBM)
)";
constexpr std::string_view kBatchLibmSincos = R"(// s[i] = sin(x[i]), c[i] = cos(x[i]) lane by lane with the C library's, as
// bipedgen_kernel_sincos does here.
template <int K>
__attribute__((always_inline)) inline void bipedgen_kernel_vsincos(const bipedgen_v* x, bipedgen_v* s,
                                                                   bipedgen_v* c) noexcept {
  for (int i = 0; i < K; ++i) {
    for (int j = 0; j < 4; ++j) {
      s[i][j] = BIPEDGEN_MATH(sin)(x[i][j]);
      c[i][j] = BIPEDGEN_MATH(cos)(x[i][j]);
    }
  }
}
)";
constexpr std::string_view kBatchFdlibmSincos = R"(#else
typedef unsigned long long bipedgen_vu __attribute__((vector_size(4 * sizeof(unsigned long long))));

// The same for the batch kernels' blocks: x[i] holds angle i of 4 samples.
// Each lane takes the scalar loop's operations in its order, so each result
// is bipedgen_kernel_sincos's bit for bit; the lanes beyond the fast path get
// the C library's as there. Inlined into each clone of a block (AVX2 and the
// baseline), whose instruction set it then uses.
template <int K>
__attribute__((always_inline)) inline void bipedgen_kernel_vsincos(const bipedgen_v* x, bipedgen_v* s,
                                                                   bipedgen_v* c) noexcept {
  const bipedgen_v kMedium = BIPEDGEN_SPLAT(8.23549666335736e+05);  // 2^19 pi/2
  const bipedgen_v kRound = BIPEDGEN_SPLAT(6.755399441055744e+15);  // 1.5 2^52
  bipedgen_m far = {0, 0, 0, 0};                                    // lanes with !(|x| < kMedium): inf and NaN too
  for (int i = 0; i < K; ++i) {
    const bipedgen_v xi = x[i];
    far |= ~(bipedgen_m)((bipedgen_v)((bipedgen_vu)xi & 0x7fffffffffffffffULL) < kMedium);
    const bipedgen_v shifted = xi * 6.36619772367581382433e-01 + kRound;
    const bipedgen_vu k = (bipedgen_vu)shifted;
    const bipedgen_v fk = shifted - kRound;
    const bipedgen_v r = xi - fk * 1.57079632673412561417e+00;
    const bipedgen_v a2 = fk * 6.07710050630396597660e-11;
    const bipedgen_v d2 = r - a2;
    const bipedgen_v b2 = d2 - r;
    const bipedgen_v e2 = (r - (d2 - b2)) - (a2 + b2);
    const bipedgen_v a3 = fk * 2.02226624871116645580e-21;
    const bipedgen_v d3 = d2 - a3;
    const bipedgen_v b3 = d3 - d2;
    const bipedgen_v e3 = (d2 - (d3 - b3)) - (a3 + b3);
    const bipedgen_v low = (e2 + e3) - fk * 8.47842766036889956997e-32;
    const bipedgen_v y0 = d3 + low;
    const bipedgen_v y1 = low - (y0 - d3);
    const bipedgen_v z = y0 * y0;
    const bipedgen_v v = z * y0;
    const bipedgen_v rs = 8.33333333332248946124e-03 +
                          z * (-1.98412698298579493134e-04 +
                               z * (2.75573137070700676789e-06 +
                                    z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)));
    const bipedgen_v sin_y = y0 - ((z * (0.5 * y1 - v * rs) - y1) - v * -1.66666666666666324348e-01);
    const bipedgen_v rc = z * (4.16666666666666019037e-02 +
                               z * (-1.38888888888741095749e-03 +
                                    z * (2.48015872894767294178e-05 +
                                         z * (-2.75573143513906633035e-07 +
                                              z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))));
    const bipedgen_v hz = 0.5 * z;
    const bipedgen_v w = 1.0 - hz;
    const bipedgen_v cos_y = w + (((1.0 - w) - hz) + (z * rc - y0 * y1));
    const bipedgen_vu sk = (bipedgen_vu)sin_y, ck = (bipedgen_vu)cos_y;
    const bipedgen_vu odd = 0ULL - (k & 1ULL);
    const bipedgen_vu si = ((sk & ~odd) | (ck & odd)) ^ ((k & 2ULL) << 62);
    const bipedgen_vu zero = (bipedgen_vu)(xi == BIPEDGEN_SPLAT(0.0));  // sin(-0) = -0
    s[i] = (bipedgen_v)(((bipedgen_vu)xi & zero) | (si & ~zero));
    c[i] = (bipedgen_v)(((ck & ~odd) | (sk & odd)) ^ (((k + 1ULL) & 2ULL) << 62));
  }
  if (far[0] | far[1] | far[2] | far[3]) {
    for (int i = 0; i < K; ++i) {
      for (int j = 0; j < 4; ++j) {
        if (!(BIPEDGEN_MATH(fabs)(x[i][j]) < 8.23549666335736e+05)) {
          s[i][j] = BIPEDGEN_MATH(sin)(x[i][j]);
          c[i][j] = BIPEDGEN_MATH(cos)(x[i][j]);
        }
      }
    }
  }
}
#endif
)";
constexpr std::string_view kBatchTail = R"(
}  // namespace
#endif
)";

}  // namespace

// float: 4 floats a vector and only the C library's vector sine and cosine
// (the float header always defines BIPEDGEN_SINCOS_LIBM).
std::string BatchPrologue(ScalarType scalar) {
  const bool f = scalar == ScalarType::kFloat;
  std::string s;
  s.reserve(kBatchHead.size() + kBatchVectorDouble.size() + kBatchMacros.size() + kBatchLibmSincos.size() +
            kBatchFdlibmSincos.size() + kBatchTail.size());
  s += kBatchHead;
  s += f ? kBatchVectorFloat : kBatchVectorDouble;
  s += kBatchMacros;
  s += kBatchLibmSincos;
  s += f ? std::string_view("#endif\n") : kBatchFdlibmSincos;
  s += kBatchTail;
  return s;
}


namespace {

// Counts what a printing pass would write: the same pass run on a Counter
// first gives the exact length to reserve, so the text is written in place.
class Counter {
 public:
  void Reserve(std::size_t) {}
  void Put(std::string_view v) { n_ += v.size(); }
  void Put(char) { ++n_; }
  void Int(std::uint64_t v) { n_ += Digits(v); }
  std::size_t size() const { return n_; }

 private:
  std::size_t n_ = 0;
};

class BatchPrinter {
 public:
  BatchPrinter(const KernelSpec& spec, const CompactProgram& p) : spec_(spec), p_(p) {
    slot_.assign(p.inputs.size(), -1);
    for (const Instr& in : p.instructions) {
      if ((in.op == OpCode::kSin || in.op == OpCode::kCos) && CodeKind(in.a) == 1) {
        int& s = slot_[CodeIndex(in.a)];
        if (s < 0) {
          s = static_cast<int>(angles_.size());
          angles_.push_back(CodeIndex(in.a));
        }
      }
    }
    used_.assign(p.inputs.size(), false);
    auto mark = [&](Code o) {
      if (o != kNone && CodeKind(o) == 1) used_[CodeIndex(o)] = true;
    };
    for (const Instr& in : p.instructions) {
      if ((in.op == OpCode::kSin || in.op == OpCode::kCos) && CodeKind(in.a) == 1) continue;
      mark(in.a);
      mark(in.b);
      mark(in.c);
    }
    for (Code o : p.outputs) mark(o);
    // Each input's and constant's text once, not at every use.
    input_name_.reserve(p.inputs.size());
    for (const InputElement& e : p.inputs) {
      input_name_.push_back("bipedgen_" + spec.arguments[static_cast<std::size_t>(e.argument)].name + "_" +
                            std::to_string(e.element));
      max_operand_ = std::max(max_operand_, input_name_.back().size());
    }
    literal_.reserve(p.constants.size());
    for (double v : p.constants) {
      const std::string text = FormatLiteral(v, spec.scalar);
      literal_.push_back(std::signbit(v) ? "(" + text + ")" : text);
      max_operand_ = std::max(max_operand_, literal_.back().size() + kSplat.size() + 1);
    }
    for (const KernelArgument& arg : spec.arguments) max_argument_ = std::max(max_argument_, arg.name.size());
  }

  // One block of 4 samples from s: loads, the sines and cosines of the
  // angles in 4-lane vectors (bipedgen_kernel_vsincos, the per-sample
  // kernel's bits), the body, stores.
  template <typename Out>
  void Block(Out& out, std::string_view ind) const {
    // The longest line, but for an argument's name in a load's row (added there).
    const std::size_t line = 4 * ind.size() + 3 * max_operand_ + 128;
    for (std::uint32_t i = 0; i < p_.inputs.size(); ++i) {
      if (!used_[i]) continue;
      out.Reserve(2 * line + max_argument_);
      out.Put(ind);
      out.Put("bipedgen_v ");
      out.Put(input_name_[i]);
      out.Put(";\n");
      out.Put(ind);
      out.Put("BIPEDGEN_LOAD(");
      out.Put(input_name_[i]);
      out.Put(", ");
      InputRow(out, i);
      out.Put(");\n");
    }
    const std::size_t k = angles_.size();
    if (k > 0) {
      out.Reserve(line);
      out.Put(ind);
      out.Put("bipedgen_v bipedgen_vangle[");
      out.Int(k);
      out.Put("], bipedgen_vsin[");
      out.Int(k);
      out.Put("], bipedgen_vcos[");
      out.Int(k);
      out.Put("];\n");
      for (std::size_t a = 0; a < k; ++a) {
        out.Reserve(line + max_argument_);
        out.Put(ind);
        out.Put("BIPEDGEN_LOAD(bipedgen_vangle[");
        out.Int(a);
        out.Put("], ");
        InputRow(out, angles_[a]);
        out.Put(");\n");
      }
      out.Reserve(line);
      out.Put(ind);
      out.Put("bipedgen_kernel_vsincos<");
      out.Int(k);
      out.Put(">(bipedgen_vangle, bipedgen_vsin, bipedgen_vcos);\n");
    }
    // Each output is stored after the instruction computing it; outputs that
    // are inputs or constants at the end, all in output order.
    const std::size_t n = p_.instructions.size();
    auto defined_at = [&](std::uint32_t o) {
      const Code c = p_.outputs[o];
      return IsTemporary(c) ? CodeIndex(c) : n;
    };
    std::vector<std::uint32_t> stores(p_.outputs.size());
    for (std::uint32_t o = 0; o < stores.size(); ++o) stores[o] = o;
    std::stable_sort(stores.begin(), stores.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return defined_at(a) < defined_at(b); });
    std::size_t next_store = 0;
    auto store = [&](std::size_t at) {
      for (; next_store < stores.size() && defined_at(stores[next_store]) == at; ++next_store) {
        const std::uint32_t o = stores[next_store];
        out.Reserve(line);
        out.Put(ind);
        out.Put("{\n");
        out.Put(ind);
        out.Put("  const bipedgen_v bipedgen_o = ");
        Op(out, p_.outputs[o], false);
        out.Put(";\n");
        out.Put(ind);
        out.Put("  BIPEDGEN_MEMCPY(out + ");
        out.Int(o);
        out.Put(" * n + s, &bipedgen_o, sizeof bipedgen_o);\n");
        out.Put(ind);
        out.Put("}\n");
      }
    };
    for (std::size_t i = 0; i < n; ++i) {
      out.Reserve(line);
      out.Put(ind);
      out.Put("const bipedgen_v t");
      out.Int(i);
      out.Put(" = ");
      Instruction(out, p_.instructions[i]);
      out.Put(";\n");
      store(i);
    }
    store(n);
  }

 private:
  static constexpr std::string_view kSplat = "BIPEDGEN_SPLAT(";

  // Element e of sample s: "name + e * n + s".
  template <typename Out>
  void InputRow(Out& out, std::uint32_t i) const {
    const InputElement& e = p_.inputs[i];
    out.Put(spec_.arguments[static_cast<std::size_t>(e.argument)].name);
    out.Put(" + ");
    out.Int(static_cast<std::uint64_t>(e.element));
    out.Put(" * n + s");
  }
  // A vector operand (constants splatted) or, with scalar_ok, a constant as is.
  template <typename Out>
  void Op(Out& out, Code o, bool scalar_ok) const {
    switch (CodeKind(o)) {
      case 0:
        out.Put('t');
        out.Int(CodeIndex(o));
        return;
      case 1:
        out.Put(input_name_[CodeIndex(o)]);
        return;
      default:
        if (scalar_ok) {
          out.Put(literal_[CodeIndex(o)]);
        } else {
          out.Put(kSplat);
          out.Put(literal_[CodeIndex(o)]);
          out.Put(')');
        }
    }
  }
  template <typename Out>
  void Instruction(Out& out, const Instr& in) const {
    const bool vec_a = CodeKind(in.a) != 2, vec_b = in.b != kNone && CodeKind(in.b) != 2;
    auto binary = [&](std::string_view op) {
      // vector op scalar is GCC's broadcast; two constants need one vector.
      Op(out, in.a, vec_b);
      out.Put(op);
      Op(out, in.b, vec_a);
    };
    auto call = [&](std::string_view macro, std::string_view fn, std::initializer_list<Code> operands) {
      out.Put(macro);
      out.Put(fn);
      bool first = fn.empty();
      for (Code o : operands) {
        if (!first) out.Put(", ");
        first = false;
        Op(out, o, false);
      }
      out.Put(')');
    };
    switch (in.op) {
      case OpCode::kAdd: binary(" + "); return;
      case OpCode::kSub: binary(" - "); return;
      case OpCode::kMul: binary(" * "); return;
      case OpCode::kDiv: binary(" / "); return;
      case OpCode::kNeg:
        out.Put('-');
        Op(out, in.a, false);
        return;
      case OpCode::kSin:
      case OpCode::kCos:
        if (CodeKind(in.a) == 1 && slot_[CodeIndex(in.a)] >= 0) {
          out.Put(in.op == OpCode::kSin ? "bipedgen_vsin[" : "bipedgen_vcos[");
          out.Int(static_cast<std::uint64_t>(slot_[CodeIndex(in.a)]));
          out.Put(']');
          return;
        }
        call("BIPEDGEN_LANEWISE(", in.op == OpCode::kSin ? "sin" : "cos", {in.a});
        return;
      case OpCode::kSqrt: call("BIPEDGEN_LANEWISE(", "sqrt", {in.a}); return;
      case OpCode::kAbs: call("BIPEDGEN_LANEWISE(", "fabs", {in.a}); return;
      case OpCode::kLess: call("BIPEDGEN_LESS(", "", {in.a, in.b}); return;
      case OpCode::kSelect: call("BIPEDGEN_SELECT(", "", {in.a, in.b, in.c}); return;
    }
  }

  const KernelSpec& spec_;
  const CompactProgram& p_;
  std::vector<int> slot_;
  std::vector<std::uint32_t> angles_;
  std::vector<bool> used_;
  std::vector<std::string> input_name_;  // by input: "bipedgen_<argument>_<element>"
  std::vector<std::string> literal_;     // by constant: its literal, parenthesised if negative
  std::size_t max_operand_ = 24;         // "t" and 20 digits, with room
  std::size_t max_argument_ = 0;         // the longest argument name
};

// At least the length of a signature's parameters and syntax beside its name.
std::size_t ParametersBound(const KernelSpec& spec) {
  std::size_t n = 64;
  for (const KernelArgument& arg : spec.arguments) n += 16 + arg.name.size();
  return n;
}

template <typename Out>
void PutBatchParameters(Out& out, const KernelSpec& spec, std::string_view count) {
  const std::string_view scalar = ScalarName(spec.scalar);
  out.Put(count);
  out.Put(" n, ");
  for (const KernelArgument& arg : spec.arguments) {
    out.Put("const ");
    out.Put(scalar);
    out.Put("* ");
    out.Put(arg.name);
    out.Put(", ");
  }
  out.Put(scalar);
  out.Put("* out");
}

template <typename Out>
void PutBatchSignature(Out& out, const KernelSpec& spec) {
  out.Put("void ");
  out.Put(spec.name);
  out.Put("Batch(");
  PutBatchParameters(out, spec, "int");
  out.Put(") noexcept");
}

// The batch entry point's definition. Outside the block, each stretch of
// text is bounded by a fixed slack, the parameters' bound or, in a loop over
// the arguments, a bound per argument.
template <typename Out>
void PutBatchSource(Out& out, const KernelSpec& spec, const BatchPrinter& printer) {
  const std::string_view scalar = ScalarName(spec.scalar);
  const std::string blocks = "bipedgen_" + SnakeCase(spec.name) + "_blocks";
  const std::size_t slack = 1024 + 4 * spec.name.size() + 2 * blocks.size() + ParametersBound(spec);
  auto per_argument = [&](const KernelArgument& arg) { out.Reserve(256 + 8 * arg.name.size()); };
  out.Reserve(slack);
  out.Put("#if defined(BIPEDGEN_BATCH_SIMD)\nnamespace {\n\n");
  out.Put("// The samples [0, n - n % 4) in blocks of 4 (n as long long: k * n + s\n// must not overflow).\n"
          "BIPEDGEN_BATCH_CLONES void ");
  out.Put(blocks);
  out.Put("(");
  PutBatchParameters(out, spec, "long long");
  out.Put(") noexcept {\n");
  for (const KernelArgument& arg : spec.arguments) {
    per_argument(arg);
    out.Put("  (void)");
    out.Put(arg.name);
    out.Put(";\n");
  }
  out.Reserve(slack);
  out.Put("  for (long long s = 0; s + 4 <= n; s += 4) {\n");
  printer.Block(out, "    ");
  out.Reserve(slack);
  out.Put("  }\n}\n\n}  // namespace\n#endif\n\n");
  PutBatchSignature(out, spec);
  out.Reserve(slack);
  out.Put(" {\n  const long long m = n;\n  long long s = 0;\n#if defined(BIPEDGEN_BATCH_SIMD)\n  ");
  out.Put(blocks);
  out.Put("(m");
  for (const KernelArgument& arg : spec.arguments) {
    per_argument(arg);
    out.Put(", ");
    out.Put(arg.name);
  }
  out.Reserve(slack);
  out.Put(", out);\n  s = m - m % 4;\n#endif\n");
  out.Put("  // The scalar fallback: gather a sample, call the kernel, scatter.\n  for (; s < n; ++s) {\n");
  for (const KernelArgument& arg : spec.arguments) {
    per_argument(arg);
    out.Put("    ");
    out.Put(scalar);
    out.Put(" bipedgen_");
    out.Put(arg.name);
    out.Put("[");
    out.Int(arg.symbols.size());
    out.Put("];\n    for (int k = 0; k < ");
    out.Int(arg.symbols.size());
    out.Put("; ++k) bipedgen_");
    out.Put(arg.name);
    out.Put("[k] = ");
    out.Put(arg.name);
    out.Put("[k * m + s];\n");
  }
  out.Reserve(slack);
  out.Put("    ");
  out.Put(scalar);
  out.Put(" bipedgen_out[");
  out.Int(spec.outputs.size());
  out.Put("];\n    ");
  out.Put(spec.name);
  out.Put("(");
  for (const KernelArgument& arg : spec.arguments) {
    per_argument(arg);
    out.Put("bipedgen_");
    out.Put(arg.name);
    out.Put(", ");
  }
  out.Reserve(slack);
  out.Put("bipedgen_out);\n    for (int k = 0; k < ");
  out.Int(spec.outputs.size());
  out.Put("; ++k) out[k * m + s] = bipedgen_out[k];\n  }\n}\n");
}

}  // namespace

void AppendBatchSignature(std::string& out, const KernelSpec& spec) {
  Writer writer(out);
  writer.Reserve(ParametersBound(spec) + spec.name.size());
  PutBatchSignature(writer, spec);
}

void AppendBatchDeclaration(std::string& out, const KernelSpec& spec) {
  out += "// " + spec.name + "Batch: n samples at once, each bit-identical to " + spec.name +
         " on that sample (same\n"
         "// operations in the same order; compile both without FMA contraction, as the\n"
         "// x86-64 baseline does). Structure of arrays: element k of sample s of every\n"
         "// argument, and output k of sample s, at [k * n + s]. Blocks of 4 samples run\n"
         "// in SIMD (an AVX2 clone where the CPU has it), the rest one by one. n >= 0;\n"
         "// out must not overlap an input. noexcept, no allocation.\n";
  AppendBatchSignature(out, spec);
  out += ";\n";
}

std::size_t BatchSourceLength(const KernelSpec& spec, const CompactProgram& program) {
  Counter counter;
  PutBatchSource(counter, spec, BatchPrinter(spec, program));
  return counter.size();
}

void AppendBatchSource(std::string& out, const KernelSpec& spec, const CompactProgram& program,
                       RunningDigest* digest) {
  Writer writer(out, digest);
  PutBatchSource(writer, spec, BatchPrinter(spec, program));
}

}  // namespace bipedgen::symbolic::internal
