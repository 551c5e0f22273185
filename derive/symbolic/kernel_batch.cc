// The batch entry point of a scheduled kernel (kernel_printer.h): the same
// instructions, printed over GCC vector types of 4 doubles so that one
// statement evaluates 4 samples. Lane j of every vector operation is the
// scalar operation on sample j (+ - * / and sqrt are IEEE, correctly
// rounded; comparisons and selects are masks), so each sample's result is
// the per-sample kernel's bit for bit, as long as neither is compiled with
// FMA contraction (x86-64's baseline has no FMA; the AVX2 clone is built
// without it).
#include <cmath>
#include <string>

#include <bipedgen/derive/symbolic/kernel_printer.h>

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

std::string Lit(double v, ScalarType scalar) {
  std::string s = FormatLiteral(v, scalar);
  return std::signbit(v) ? std::string("(").append(s).append(")") : s;
}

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
  }

  std::string InputName(std::uint32_t i) const {
    const InputElement& e = p_.inputs[i];
    return "bipedgen_" + spec_.arguments[static_cast<std::size_t>(e.argument)].name + "_" + std::to_string(e.element);
  }
  std::string InputRow(std::uint32_t i) const {
    const InputElement& e = p_.inputs[i];
    return spec_.arguments[static_cast<std::size_t>(e.argument)].name + " + " + std::to_string(e.element) + " * n + s";
  }
  // A vector operand (constants splatted) or, with scalar_ok, a constant as is.
  std::string Op(Code o, bool scalar_ok) const {
    switch (CodeKind(o)) {
      case 0: return std::string("t").append(std::to_string(CodeIndex(o)));
      case 1: return InputName(CodeIndex(o));
      default: {
        const double v = p_.constants[CodeIndex(o)];
        return scalar_ok ? Lit(v, spec_.scalar) : std::string("BIPEDGEN_SPLAT(").append(Lit(v, spec_.scalar)).append(")");
      }
    }
  }
  std::string Instruction(const Instr& in) const {
    const bool vec_a = CodeKind(in.a) != 2, vec_b = in.b != kNone && CodeKind(in.b) != 2;
    auto binary = [&](const char* op) {
      // vector op scalar is GCC's broadcast; two constants need one vector.
      return Op(in.a, vec_b) + op + Op(in.b, vec_a);
    };
    auto lanewise = [&](const char* fn) { return std::string("BIPEDGEN_LANEWISE(") + fn + ", " + Op(in.a, false) + ")"; };
    switch (in.op) {
      case OpCode::kAdd: return binary(" + ");
      case OpCode::kSub: return binary(" - ");
      case OpCode::kMul: return binary(" * ");
      case OpCode::kDiv: return binary(" / ");
      case OpCode::kNeg: return std::string("-").append(Op(in.a, false));
      case OpCode::kSin:
      case OpCode::kCos:
        if (CodeKind(in.a) == 1 && slot_[CodeIndex(in.a)] >= 0)
          return std::string(in.op == OpCode::kSin ? "bipedgen_vsin[" : "bipedgen_vcos[") +
                 std::to_string(slot_[CodeIndex(in.a)]) + "]";
        return lanewise(in.op == OpCode::kSin ? "sin" : "cos");
      case OpCode::kSqrt: return lanewise("sqrt");
      case OpCode::kAbs: return lanewise("fabs");
      case OpCode::kLess: return "BIPEDGEN_LESS(" + Op(in.a, false) + ", " + Op(in.b, false) + ")";
      case OpCode::kSelect:
        return "BIPEDGEN_SELECT(" + Op(in.a, false) + ", " + Op(in.b, false) + ", " + Op(in.c, false) + ")";
    }
    return {};
  }

  // One block of 4 samples from s: loads, the sines and cosines of the
  // angles in 4-lane vectors (bipedgen_kernel_vsincos, the per-sample
  // kernel's bits), the body, stores.
  void Block(std::string& out, const std::string& ind) const {
    for (std::uint32_t i = 0; i < p_.inputs.size(); ++i) {
      if (!used_[i]) continue;
      out += ind + "bipedgen_v " + InputName(i) + ";\n";
      out += ind + "BIPEDGEN_LOAD(" + InputName(i) + ", " + InputRow(i) + ");\n";
    }
    const std::string k = std::to_string(angles_.size());
    if (!angles_.empty()) {
      out += ind + "bipedgen_v bipedgen_vangle[" + k + "], bipedgen_vsin[" + k + "], bipedgen_vcos[" + k + "];\n";
      for (std::size_t a = 0; a < angles_.size(); ++a)
        out += ind + "BIPEDGEN_LOAD(bipedgen_vangle[" + std::to_string(a) + "], " + InputRow(angles_[a]) + ");\n";
      out += ind + "bipedgen_kernel_vsincos<" + k + ">(bipedgen_vangle, bipedgen_vsin, bipedgen_vcos);\n";
    }
    const std::size_t n = p_.instructions.size();
    std::vector<std::vector<std::uint32_t>> stores(n + 1);
    for (std::uint32_t o = 0; o < p_.outputs.size(); ++o) {
      const Code c = p_.outputs[o];
      stores[IsTemporary(c) ? CodeIndex(c) : n].push_back(o);
    }
    auto store = [&](std::size_t at) {
      for (std::uint32_t o : stores[at]) {
        const std::string dst = "out + " + std::to_string(o) + " * n + s";
        const Code c = p_.outputs[o];
        out += ind + "{\n" + ind + "  const bipedgen_v bipedgen_o = " + Op(c, false) + ";\n";
        out += ind + "  BIPEDGEN_MEMCPY(" + dst + ", &bipedgen_o, sizeof bipedgen_o);\n" + ind + "}\n";
      }
    };
    for (std::size_t i = 0; i < n; ++i) {
      out += ind + "const bipedgen_v t" + std::to_string(i) + " = " + Instruction(p_.instructions[i]) + ";\n";
      store(i);
    }
    store(n);
  }

 private:
  const KernelSpec& spec_;
  const CompactProgram& p_;
  std::vector<int> slot_;
  std::vector<std::uint32_t> angles_;
  std::vector<bool> used_;
};

void AppendBatchParameters(std::string& out, const KernelSpec& spec, const char* count = "int") {
  const std::string scalar(ScalarName(spec.scalar));
  out += count;
  out += " n, ";
  for (const KernelArgument& arg : spec.arguments) out += "const " + scalar + "* " + arg.name + ", ";
  out += scalar + "* out";
}

}  // namespace

void AppendBatchSignature(std::string& out, const KernelSpec& spec) {
  out += "void " + spec.name + "Batch(";
  AppendBatchParameters(out, spec);
  out += ") noexcept";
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

void AppendBatchSource(std::string& out, const KernelSpec& spec, const CompactProgram& program) {
  const std::string blocks = "bipedgen_" + SnakeCase(spec.name) + "_blocks";
  out += "#if defined(BIPEDGEN_BATCH_SIMD)\nnamespace {\n\n";
  out += "// The samples [0, n - n % 4) in blocks of 4 (n as long long: k * n + s\n// must not overflow).\nBIPEDGEN_BATCH_CLONES void " + blocks + "(";
  AppendBatchParameters(out, spec, "long long");
  out += ") noexcept {\n";
  for (const KernelArgument& arg : spec.arguments) out += "  (void)" + arg.name + ";\n";
  out += "  for (long long s = 0; s + 4 <= n; s += 4) {\n";
  BatchPrinter(spec, program).Block(out, "    ");
  out += "  }\n}\n\n}  // namespace\n#endif\n\n";
  AppendBatchSignature(out, spec);
  out += " {\n  const long long m = n;\n  long long s = 0;\n#if defined(BIPEDGEN_BATCH_SIMD)\n  " + blocks + "(m";
  for (const KernelArgument& arg : spec.arguments) out += ", " + arg.name;
  out += ", out);\n  s = m - m % 4;\n#endif\n";
  out += "  // The scalar fallback: gather a sample, call the kernel, scatter.\n  for (; s < n; ++s) {\n";
  const std::string scalar(ScalarName(spec.scalar));
  for (const KernelArgument& arg : spec.arguments) {
    const std::string size = std::to_string(arg.symbols.size());
    out += "    " + scalar + " bipedgen_" + arg.name + "[" + size + "];\n";
    out += "    for (int k = 0; k < " + size + "; ++k) bipedgen_" + arg.name + "[k] = " + arg.name + "[k * m + s];\n";
  }
  const std::string outs = std::to_string(spec.outputs.size());
  out += "    " + scalar + " bipedgen_out[" + outs + "];\n    " + spec.name + "(";
  for (const KernelArgument& arg : spec.arguments) out += "bipedgen_" + arg.name + ", ";
  out += "bipedgen_out);\n    for (int k = 0; k < " + outs + "; ++k) out[k * m + s] = bipedgen_out[k];\n  }\n}\n";
}

}  // namespace bipedgen::symbolic::internal
