// Scheduling, common-subexpression elimination and C++ emission of kernels
// (in the manner of CasADi's code generator): the outputs' DAG is flattened
// into an ordered instruction list, and the code is printed from that list.
//
// Schedule:
//   * every node is lowered once (CSE through interning), and the instruction
//     list is value-numbered, so an operation on the same operands is computed
//     once (e.g. sin(x) and cos(x) each once, x*x shared by x^2 and x^3);
//   * integer powers become multiplications by repeated squaring (x^3 -> t*x
//     with t = x*x), x^-n becomes 1/(x^n); a product with negative powers is one
//     division a*b/(c*d); a sum's negative terms are subtractions; -x is a
//     negation; a negative coefficient c*m is printed as a multiplication by c;
//     terms of one sum sharing a coefficient magnitude are summed before one
//     multiplication (0.4*a - 0.4*b -> 0.4*(a - b));
//   * dead instructions are removed, temporaries numbered in program order.
// Determinism: the order never depends on node ids (i.e. on construction
// order). Each node gets a structural rank (by height, kind, constant value,
// symbol name, exponent and its children's ranks); operands of + and * and the
// traversal of children follow ranks, outputs are visited in spec order. The
// same spec therefore gives byte-identical text in every process.
//
// Division audit: every division's denominator is a product of bases b^k (the
// bases of the negative powers). Emit requires an entry in
// KernelSpec::denominators either for the whole denominator expression or for
// every base, and throws std::invalid_argument naming the first unaudited one.
//
// Errors: malformed specs (non-identifier names, a symbol used by an output
// but not an element of any argument, a symbol in two arguments, element_names
// of the wrong size) throw std::invalid_argument.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include <bipedgen/derive/symbolic/expr.h>

namespace bipedgen::symbolic {

// Becomes the parameter `const Scalar* name`; element i is symbols[i].
// element_names is empty (elements then named by their symbols) or one per symbol.
struct KernelArgument {
  std::string name;
  std::vector<Expr> symbols;
  std::vector<std::string> element_names;
  std::string doc;
};

// All outputs go into one `Scalar* out` array, in order.
struct KernelOutput {
  std::string name;
  Expr value;
  std::string doc;
};

// Why a denominator cannot vanish.
struct DivisionReason {
  enum class Kind {
    kBounded,   // bounded away from zero on the documented domain
    kGuarded,   // a select guards the quotient where it vanishes
    kConstant,  // constant by construction
  } kind;
  std::string text;
};

std::string_view DivisionReasonName(DivisionReason::Kind kind);  // "bounded", ...

// The scalar type of an emitted kernel's arguments, temporaries and literals.
// float literals are the correctly rounded floats of the constants (FloatOf);
// a non-zero constant that rounds to 0 or beyond float's range throws.
enum class ScalarType : std::uint8_t { kDouble, kFloat };
std::string_view ScalarName(ScalarType scalar);  // "double", "float"

struct KernelSpec {
  std::string name;  // C++ identifier, e.g. "ZmpLeftSupport"
  std::string ns = "bipedgen::kernels";
  ScalarType scalar = ScalarType::kDouble;  // ignored by header_only_template (Scalar)
  std::string doc;  // one paragraph, goes into the header comment
  std::vector<KernelArgument> arguments;
  std::vector<KernelOutput> outputs;
  // denominator expression (or base) -> reason; see "Division audit" above.
  std::unordered_map<Expr, DivisionReason> denominators;
  std::string generator;   // e.g. "bipedgen derive", for the banner
  std::string regenerate;  // command for the banner; defaults to generator
};

enum class OpCode : std::uint8_t { kAdd, kSub, kMul, kDiv, kNeg, kSin, kCos, kSqrt, kAbs, kLess, kSelect };

std::string_view OpCodeName(OpCode op);
int OperandCount(OpCode op);

struct Operand {
  enum class Kind : std::uint8_t { kTemporary, kInput, kConstant } kind = Kind::kConstant;
  int index = 0;    // temporary number, or argument index for inputs
  int element = 0;  // element within the argument (inputs)
  double value = 0.0;  // constants
  bool operator==(const Operand&) const = default;
};

// result = op(operands[0..OperandCount(op))). kLess gives 1 or 0; kSelect is
// operands[0] != 0 ? operands[1] : operands[2].
struct Instruction {
  OpCode op;
  std::array<Operand, 3> operands;
  int result;  // temporary number (== position in the program)
};

// A scheduled division: instruction `instruction` divides by `denominator`,
// the product of factors[i]^powers[i].
struct Division {
  int instruction;
  Expr denominator;
  std::vector<Expr> factors;
  std::vector<int> powers;
};

struct OpCounts {
  int add = 0, sub = 0, mul = 0, div = 0, neg = 0, sin = 0, cos = 0, sqrt = 0, abs = 0, select = 0,
      compare = 0;
  int total_arithmetic() const { return add + sub + mul + div + neg; }  // + - * / neg
  bool operator==(const OpCounts&) const = default;
};

struct Program {
  std::vector<Instruction> instructions;
  std::vector<Operand> outputs;  // one per KernelSpec output
  std::vector<int> argument_sizes;
  std::vector<Division> divisions;
  OpCounts ops;
  int temporaries = 0;
  // The most temporaries live at once (computed and still to be read by a
  // later instruction; each output is stored as soon as it is computed): what
  // the compiler must hold in registers or spill to the stack.
  int max_live = 0;
};

// Flattens the outputs' DAG into an ordered instruction list: each shared node
// once, dead code removed, deterministic structural topological order.
Program Schedule(const KernelSpec& spec);

// Runs a program on argument values (arguments[i].size() must equal
// argument_sizes[i], else std::invalid_argument). Returns the outputs.
std::vector<double> Interpret(const Program& program, std::span<const std::vector<double>> arguments);

struct EmittedKernel {
  std::string header;
  std::string source;  // empty for header_only_template
  std::string manifest_json;
  OpCounts ops;
  int temporaries = 0;
  int max_live = 0;  // Program::max_live
  std::string header_name;  // snake_case file names, e.g. "zmp_left_support.h"
  std::string source_name;
};

struct EmitOptions {
  bool header_only_template = false;  // template <typename Scalar> in the header instead of spec.scalar in .h/.cc
  std::string include_prefix;  // how the .cc includes its header; empty: beside it
  // Also NameBatch(n, args..., out): n samples in structure-of-arrays layout,
  // bit-identical to the per-sample kernel (the header's comment). Sources only.
  bool batch = false;
};

// Schedules and prints the kernel. Throws std::invalid_argument for an
// unaudited division (naming the denominator) or a malformed spec. The source
// includes include_prefix + kKernelMathHeaderName, which the caller writes
// once beside the kernels (KernelMathHeader).
EmittedKernel Emit(const KernelSpec& spec, const EmitOptions& options = {});

// The header every emitted source includes (never a kernel's own header): the
// math macros (BIPEDGEN_MATH: gcc's and clang's built-ins, std:: elsewhere),
// the sine and cosine of the kernels' input angles (fdlibm's method, scalar
// and, for the batch blocks, in 4-lane vectors with the same bits), and the
// batch kernels' vector helpers. Its definitions have internal linkage (an
// anonymous namespace), so each source has its own copy, as when they were
// pasted into each source. generator and regenerate go into the banner, as a
// KernelSpec's. For float kernels (ScalarType::kFloat) BIPEDGEN_MATH(fn) is
// the float function (sinf, sqrtf, ...), the vectors hold 4 floats and the
// angles' sines and cosines are the C library's sinf and cosf: fdlibm's
// reduction is written for double.
inline constexpr std::string_view kKernelMathHeaderName = "kernel_math.h";
std::string KernelMathHeader(std::string_view generator, std::string_view regenerate = {},
                             ScalarType scalar = ScalarType::kDouble);

// Emit's texts and schedules are large buffers (100 KiB to a few MiB) freed
// after each kernel. glibc maps blocks above its mmap threshold (128 KiB at
// start) afresh each time and returns the top of its heap to the system past
// its trim threshold, so a program emitting kernels one after another faults
// their pages in again every time (~45 faults a core kernel, a third of its
// warm time; 800 for a 48-joint chain). This raises both thresholds (to 8 and
// 16 MiB, where glibc's own adjustment would settle) for the whole process:
// the program's choice, so a program calls it, once, at start-up. No effect
// without glibc.
void KeepLargeBuffersMapped() noexcept;

// "ZmpLeftSupport" -> "zmp_left_support".
std::string SnakeCase(std::string_view name);
// Shortest round-trip text of v, always with '.' or an exponent ("2.0").
std::string FormatDouble(double v);
// The correctly rounded float of the constant v stands for: of the exact
// rational num/den (den <= 10^6) whose nearest double v is, as the engine
// reads a double (number.h), else of v itself. The schedule holds constants
// as doubles, so a rational with a larger denominator is its double here.
float FloatOf(double v);
// The float of num/den (den > 0) rounded to nearest, ties to even, in exact
// integer arithmetic (no double rounding through a double). Always a normal
// float or 0: |num/den| lies in [2^-63, 2^63].
float RoundedFloat(std::int64_t num, std::int64_t den);
// Shortest round-trip text of a float with its suffix ("2.0f", "0.1f", "1e-05f").
std::string FormatFloat(float v);
// A literal of the scalar type: FormatDouble(v), or FormatFloat(FloatOf(v)).
std::string FormatLiteral(double v, ScalarType scalar);
// FNV-1a 64-bit hash of text.
std::uint64_t Fnv1a64(std::string_view text);

}  // namespace bipedgen::symbolic
