// Scheduling, CSE and emission: the instruction list against the DAG, the
// compiled emitted code against the instruction list, determinism across
// construction orders and processes, the printed forms, and the division audit.
#include <bipedgen/derive/symbolic/kernel.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>

#include <bipedgen/derive/symbolic/differentiate.h>
#include <bipedgen/derive/symbolic/evaluate.h>
#include "gen/sym_test_mech.h"
#include "gen/sym_test_trig.h"
#include "random_expr.h"
#include "template_instances.h"
#include "test_kernels.h"

namespace bipedgen::symbolic {
namespace {

// s followed by i (a helper: "s" + std::to_string(i) trips GCC 12's -Wrestrict).
inline std::string Numbered(const char* s, std::size_t i) {
  std::string out = s;
  out += std::to_string(i);
  return out;
}


std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << "cannot read " << path;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Random argument values: angles in [-1.2, 1.2], except ka2/gamma in [0.5, 2].
std::vector<std::vector<double>> RandomArguments(const KernelSpec& spec, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.2, 1.2), pos(0.5, 2.0);
  std::vector<std::vector<double>> args;
  for (const auto& arg : spec.arguments) {
    std::vector<double> v;
    for (const Expr& s : arg.symbols) v.push_back(s.symbol_name() == "ka2" ? pos(rng) : u(rng));
    args.push_back(v);
  }
  return args;
}

Environment<double> EnvironmentOf(const KernelSpec& spec, const std::vector<std::vector<double>>& args) {
  Environment<double> env;
  for (std::size_t a = 0; a < spec.arguments.size(); ++a) {
    for (std::size_t i = 0; i < spec.arguments[a].symbols.size(); ++i) env[spec.arguments[a].symbols[i]] = args[a][i];
  }
  return env;
}

void ExpectRelativeNear(double got, double want, double rel, const std::string& what) {
  EXPECT_LE(std::abs(got - want), rel * std::max(1.0, std::abs(want))) << what << ": got " << got << ", want " << want;
}

TEST(symbolic_kernel, ScheduleOfRandomExpressionsAgreesWithEvaluate) {
  testing::RandomExprGenerator gen(23);
  const auto& s = gen.symbols();
  KernelSpec spec;
  spec.name = "RandomKernel";
  spec.arguments = {{"x", {s[0], s[1], s[2], s[3]}, {}, ""}};
  for (int i = 0; i < 40; ++i) spec.outputs.push_back({Numbered("r", i), gen.Make(5).expr, ""});
  // Shared sub-expressions across outputs.
  spec.outputs.push_back({"sum", spec.outputs[0].value + spec.outputs[1].value * spec.outputs[2].value, ""});
  Program program = Schedule(spec);
  EXPECT_EQ(program.temporaries, static_cast<int>(program.instructions.size()));
  for (int k = 0; k < 20; ++k) {
    auto p = gen.Point();
    std::vector<std::vector<double>> args = {{p[0], p[1], p[2], p[3]}};
    auto interpreted = Interpret(program, args);
    std::vector<Expr> fs;
    for (const auto& o : spec.outputs) fs.push_back(o.value);
    auto evaluated = Evaluate(fs, EnvironmentOf(spec, args));
    for (std::size_t i = 0; i < fs.size(); ++i) {
      ExpectRelativeNear(interpreted[i], evaluated[i], 1e-9, spec.outputs[i].value.ToString());
    }
  }
  // Every instruction's operands are earlier temporaries (topological order).
  for (const auto& in : program.instructions) {
    for (int k = 0; k < OperandCount(in.op); ++k) {
      const Operand& o = in.operands[static_cast<std::size_t>(k)];
      if (o.kind == Operand::Kind::kTemporary) {
        EXPECT_LT(o.index, in.result);
      }
    }
  }
  // max_live against a direct simulation: the set of values computed and
  // still to be read by a later instruction after each one (an output is
  // stored as soon as it is computed).
  std::set<int> live;
  std::size_t most = 0;
  auto read_later = [&](int t, std::size_t after) {
    for (std::size_t j = after + 1; j < program.instructions.size(); ++j)
      for (int k = 0; k < OperandCount(program.instructions[j].op); ++k) {
        const Operand& o = program.instructions[j].operands[static_cast<std::size_t>(k)];
        if (o.kind == Operand::Kind::kTemporary && o.index == t) return true;
      }
    return false;
  };
  for (std::size_t i = 0; i < program.instructions.size(); ++i) {
    live.insert(static_cast<int>(i));
    std::erase_if(live, [&](int t) { return !read_later(t, i); });
    most = std::max(most, live.size());
  }
  EXPECT_EQ(program.max_live, static_cast<int>(most));
  EXPECT_GT(program.max_live, 1);
  std::vector<std::vector<double>> wrong = {{1.0}};
  EXPECT_THROW(Interpret(program, wrong), std::invalid_argument);
}

TEST(symbolic_kernel, SharedNodesAndPowersAreComputedOnce) {
  Expr x = Expr::Symbol("cse_x"), y = Expr::Symbol("cse_y");
  KernelSpec spec;
  spec.name = "Cse";
  spec.arguments = {{"v", {x, y}, {}, ""}};
  spec.outputs = {{"a", sin(x) * cos(x) + sin(x), ""}, {"b", cos(x) * pow(x, 3), ""}, {"c", pow(x, 2) - y, ""}};
  Program p = Schedule(spec);
  EXPECT_EQ(p.ops.sin, 1);
  EXPECT_EQ(p.ops.cos, 1);
  // x*x once, t*x once for x^3, sin*cos, +sin, cos*x^3, x^2 - y.
  EXPECT_EQ(p.ops.mul, 4);
  EXPECT_EQ(p.ops.add, 1);
  EXPECT_EQ(p.ops.sub, 1);
  EXPECT_EQ(p.ops.total_arithmetic(), 6);
  // A shared coefficient magnitude is multiplied once: 0.4*(x - y) + 3.
  spec.outputs = {{"d", 0.4 * x - 0.4 * y + 3, ""}};
  Program q = Schedule(spec);
  EXPECT_EQ(q.ops.mul, 1);
  EXPECT_EQ(q.ops.sub, 1);
  EXPECT_EQ(q.ops.add, 1);
  std::vector<std::vector<double>> args = {{0.3, -1.1}};
  EXPECT_NEAR(Interpret(q, args)[0], 0.4 * 0.3 + 0.4 * 1.1 + 3, 1e-15);
}

// A denominator several products share is inverted once: x/m, y/m, -z/m ->
// r = 1/m and three products; a lone one stays a division.
TEST(symbolic_kernel, SharedDenominatorsAreInvertedOnce) {
  Expr x = Expr::Symbol("rcp_x"), y = Expr::Symbol("rcp_y"), z = Expr::Symbol("rcp_z"), m = Expr::Symbol("rcp_m"),
       d = Expr::Symbol("rcp_d");
  KernelSpec spec;
  spec.name = "Reciprocal";
  spec.arguments = {{"v", {x, y, z, m, d}, {}, ""}};
  spec.outputs = {{"a", x / m, ""}, {"b", y / m, ""}, {"c", -z / m, ""}, {"e", x / d, ""}};
  spec.denominators[m] = {DivisionReason::Kind::kBounded, "m > 0"};
  spec.denominators[d] = {DivisionReason::Kind::kBounded, "d > 0"};
  Program p = Schedule(spec);
  EXPECT_EQ(p.ops.div, 2);  // 1/m and x/d
  EXPECT_EQ(p.ops.mul, 3);
  ASSERT_EQ(p.divisions.size(), 2u);
  const std::vector<std::vector<double>> args = {{0.3, -1.1, 2.5, 0.7, 1.9}};
  const std::vector<double> out = Interpret(p, args);
  EXPECT_NEAR(out[0], 0.3 / 0.7, 1e-15);
  EXPECT_NEAR(out[1], -1.1 / 0.7, 1e-15);
  EXPECT_NEAR(out[2], -2.5 / 0.7, 1e-15);
  EXPECT_DOUBLE_EQ(out[3], 0.3 / 1.9);
}

// Flattened sums of a chain's points: a sum containing all of an earlier one's
// terms starts from its value, and terms of magnitude 1 come first so that
// leading partial sums are shared. Heights (hence ranks) are set by the terms'
// depth: x, y are symbols; u, v products; w a product of a sine.
TEST(symbolic_kernel, SumsShareTheirCommonParts) {
  const Expr x = Expr::Symbol("ssp_x"), y = Expr::Symbol("ssp_y"), z = Expr::Symbol("ssp_z");
  const Expr u = x * y, v = y * z, w = z * sin(x * z);
  KernelSpec spec;
  spec.name = "SharedSums";
  spec.arguments = {{"q", {x, y, z}, {}, ""}};
  // v + w lowered first; x + v + w ranks x first, so only reuse shares v + w.
  spec.outputs = {{"a", v + w, ""}, {"b", x + v + w, ""}};
  Program p = Schedule(spec);
  EXPECT_EQ(p.ops.add, 2);
  const std::vector<std::vector<double>> args = {{0.3, -1.1, 2.5}};
  const double vv = -1.1 * 2.5, ww = 2.5 * std::sin(0.3 * 2.5);
  std::vector<double> out = Interpret(p, args);
  EXPECT_NEAR(out[0], vv + ww, 1e-15);
  EXPECT_NEAR(out[1], 0.3 + vv + ww, 1e-15);
  // u + v + w, then 0.5 x + 0.5 y + u + v: u + v first (shared), then 0.5 (x + y).
  spec.outputs = {{"a", u + v + w, ""}, {"b", 0.5 * x + 0.5 * y + u + v, ""}};
  p = Schedule(spec);
  EXPECT_EQ(p.ops.add, 4);
  EXPECT_EQ(p.ops.mul, 5);  // u, v, x z, z sin(x z), 0.5 (x + y)
  out = Interpret(p, args);
  EXPECT_NEAR(out[1], 0.5 * (0.3 - 1.1) + 0.3 * -1.1 + vv, 1e-15);
}

TEST(symbolic_kernel, CompiledKernelsAgreeWithInterpreter) {
  std::mt19937_64 rng(3);
  KernelSpec trig = testing::MakeTrigKernel(false);
  KernelSpec mech = testing::MakeMechKernel(false);
  Program trig_program = Schedule(trig), mech_program = Schedule(mech);
  static_assert(symbolic_test::SymTestTrigDims::kQ == 3);
  static_assert(symbolic_test::SymTestTrigDims::kP == 1);
  static_assert(symbolic_test::SymTestMechDims::kOut == 4);
  ASSERT_EQ(symbolic_test::SymTestTrigDims::kOut, static_cast<int>(trig.outputs.size()));
  EXPECT_STREQ(symbolic_test::kSymTestTrigOutputNames[3], "o3");
  EXPECT_STREQ(symbolic_test::kSymTestMechOutputNames[0], "zmp_x");
  for (int k = 0; k < 200; ++k) {
    auto args = RandomArguments(trig, rng);
    auto want = Interpret(trig_program, args);
    double out[symbolic_test::SymTestTrigDims::kOut];
    symbolic_test::SymTestTrig(args[0].data(), args[1].data(), out);
    auto dag = Evaluate(std::vector<Expr>{trig.outputs[3].value}, EnvironmentOf(trig, args));
    ExpectRelativeNear(want[3], dag[0], 1e-12, "trig o3 interpreter vs DAG");
    for (std::size_t i = 0; i < want.size(); ++i) ExpectRelativeNear(out[i], want[i], 1e-14, "trig " + trig.outputs[i].name);

    auto margs = RandomArguments(mech, rng);
    auto mwant = Interpret(mech_program, margs);
    double mout[symbolic_test::SymTestMechDims::kOut], tout[4];
    float fout[4];
    symbolic_test::SymTestMech(margs[0].data(), margs[1].data(), margs[2].data(), mout);
    testing::MechTemplateDouble(margs[0].data(), margs[1].data(), margs[2].data(), tout);
    float fq[2], fqd[2], fqdd[2];
    for (int i = 0; i < 2; ++i) {
      fq[i] = static_cast<float>(margs[0][static_cast<std::size_t>(i)]);
      fqd[i] = static_cast<float>(margs[1][static_cast<std::size_t>(i)]);
      fqdd[i] = static_cast<float>(margs[2][static_cast<std::size_t>(i)]);
    }
    testing::MechTemplateFloat(fq, fqd, fqdd, fout);
    for (std::size_t i = 0; i < mwant.size(); ++i) {
      ExpectRelativeNear(mout[i], mwant[i], 1e-14, "mech " + mech.outputs[i].name);
      ExpectRelativeNear(tout[i], mwant[i], 1e-14, "mech template " + mech.outputs[i].name);
      // float: inputs rounded to float too, so only a loose check.
      ExpectRelativeNear(fout[i], mwant[i], 1e-2, "mech float " + mech.outputs[i].name);
    }
  }
}

TEST(symbolic_kernel, EmissionIsDeterministicAcrossRunsAndConstructionOrders) {
  EmitOptions options;
  options.include_prefix = "gen/";
  EmittedKernel a = Emit(testing::MakeTrigKernel(false), options);
  EmittedKernel b = Emit(testing::MakeTrigKernel(false), options);
  EXPECT_EQ(a.header, b.header);
  EXPECT_EQ(a.source, b.source);
  EXPECT_EQ(a.manifest_json, b.manifest_json);
  // In this process, the shuffled construction reuses nodes created above, so
  // the real check is against the generator's fresh --shuffled process.
  EmittedKernel c = Emit(testing::MakeTrigKernel(true), options);
  EXPECT_EQ(a.source, c.source);
  const std::string gen = SYMBOLIC_GEN_DIR, shuffled = SYMBOLIC_GEN_SHUFFLED_DIR;
  for (const char* f : {"sym_test_trig.h", "sym_test_trig.cc", "sym_test_trig.json", "sym_test_mech.h",
                        "sym_test_mech.cc", "sym_test_mech.json", "sym_test_mech_t.h", "sym_test_mech_t.json"}) {
    std::string normal = ReadFile(gen + "/" + f);
    EXPECT_FALSE(normal.empty()) << f;
    EXPECT_EQ(normal, ReadFile(shuffled + "/" + f)) << f << " differs between construction orders";
  }
  // The generator's output equals this process's (different ids again).
  EXPECT_EQ(ReadFile(gen + "/sym_test_trig.cc"), a.source);
  EXPECT_EQ(ReadFile(gen + "/sym_test_trig.h"), a.header);
  EXPECT_EQ(ReadFile(gen + "/sym_test_trig.json"), a.manifest_json);
}

int CountOf(const std::string& text, const std::string& needle) {
  int n = 0;
  for (std::size_t pos = text.find(needle); pos != std::string::npos; pos = text.find(needle, pos + 1)) ++n;
  return n;
}

TEST(symbolic_kernel, PrintedFormsAndOpCounts) {
  EmitOptions options;
  options.include_prefix = "gen/";
  KernelSpec spec = testing::MakeTrigKernel(false);
  EmittedKernel k = Emit(spec, options);
  const std::string& src = k.source;
  EXPECT_EQ(src.rfind("// Generated by symbolic_kernel_gen. Do not edit. Regenerate: ", 0), 0u);
  EXPECT_NE(src.find("// Digest: fnv1a64:"), std::string::npos);
  EXPECT_NE(k.header.find("struct SymTestTrigDims {"), std::string::npos);
  EXPECT_NE(k.header.find("inline constexpr const char* kSymTestTrigOutputNames[] = {"), std::string::npos);
  EXPECT_NE(k.header.find("void SymTestTrig(const double* q, const double* p, double* out) noexcept;"),
            std::string::npos);
  EXPECT_NE(k.header.find("namespace bipedgen {\nnamespace symbolic_test {"), std::string::npos);
  EXPECT_NE(src.find("#include \"gen/sym_test_trig.h\""), std::string::npos);
  EXPECT_EQ(src.find("pow("), std::string::npos);
  EXPECT_EQ(src.find("iostream"), std::string::npos);
  // The inputs' sines and cosines in one batch, each input once; taken from it by slot.
  EXPECT_EQ(CountOf(src, "bipedgen_kernel_sincos<4>(bipedgen_angle, bipedgen_sin, bipedgen_cos);"), 1);
  EXPECT_EQ(CountOf(src, "const double bipedgen_angle[4] = {q[0], q[1], q[2], p[0]};"), 1);
  EXPECT_EQ(CountOf(src, "BIPEDGEN_MATH(sin)(q["), 0);
  // The math comes from the one shared header, not pasted into the source:
  // built-ins under gcc and clang, <cmath> elsewhere.
  EXPECT_NE(src.find("#include \"gen/sym_test_trig.h\"\n#include \"gen/kernel_math.h\"\n"), std::string::npos);
  EXPECT_EQ(src.find("#define BIPEDGEN_MATH"), std::string::npos);
  EXPECT_EQ(src.find("#undef"), std::string::npos);
  const std::string math = KernelMathHeader("symbolic_kernel_gen");
  EXPECT_EQ(math.rfind("// Generated by symbolic_kernel_gen. Do not edit. Regenerate: symbolic_kernel_gen\n// Digest: fnv1a64:", 0), 0u);
  EXPECT_NE(math.find("#pragma once\n"), std::string::npos);
  EXPECT_NE(math.find("#if defined(__GNUC__)\n#define BIPEDGEN_MATH(fn) __builtin_##fn\n"), std::string::npos);
  EXPECT_NE(math.find("#else\n#include <cmath>\n#include <cstring>\n#define BIPEDGEN_MATH(fn) std::fn\n"),
            std::string::npos);
  EXPECT_NE(math.find("void bipedgen_kernel_vsincos("), std::string::npos);
  EXPECT_EQ(ReadFile(std::string(SYMBOLIC_GEN_DIR) + "/kernel_math.h"), math);
  EXPECT_EQ(CountOf(src, "q[0] * q[0]"), 1);  // x^2 once, shared by x^3, x^4, x^5
  EXPECT_NE(src.find("0.1 * "), std::string::npos);
  EXPECT_NE(src.find("out[6] = 2.5;"), std::string::npos);
  EXPECT_NE(src.find("out[7] = p[0];"), std::string::npos);
  EXPECT_NE(src.find("= 1.0 / t"), std::string::npos);  // x^-2 -> 1/(x*x)
  EXPECT_NE(src.find("= -t"), std::string::npos);       // negation
  for (std::size_t i = 0; i < spec.outputs.size(); ++i) EXPECT_EQ(CountOf(src, Numbered("out[", i) + "] ="), 1);
  // Count the operators actually printed, one per instruction line.
  OpCounts printed;
  std::regex line(R"(const double t\d+ = (.*);)");
  for (auto it = std::sregex_iterator(src.begin(), src.end(), line); it != std::sregex_iterator(); ++it) {
    std::string rhs = (*it)[1];
    if (rhs.find(" != ") != std::string::npos) ++printed.select;
    else if (rhs.find(" < ") != std::string::npos) ++printed.compare;
    else if (rhs.find("BIPEDGEN_MATH(sin)(") == 0 || rhs.find("bipedgen_sin[") == 0) ++printed.sin;
    else if (rhs.find("BIPEDGEN_MATH(cos)(") == 0 || rhs.find("bipedgen_cos[") == 0) ++printed.cos;
    else if (rhs.find("BIPEDGEN_MATH(sqrt)(") == 0) ++printed.sqrt;
    else if (rhs.find("BIPEDGEN_MATH(fabs)(") == 0) ++printed.abs;
    else if (rhs.find(" + ") != std::string::npos) ++printed.add;
    else if (rhs.find(" - ") != std::string::npos) ++printed.sub;
    else if (rhs.find(" * ") != std::string::npos) ++printed.mul;
    else if (rhs.find(" / ") != std::string::npos) ++printed.div;
    else if (rhs[0] == '-') ++printed.neg;
    else ADD_FAILURE() << "unclassified: " << rhs;
  }
  EXPECT_EQ(printed, k.ops);
  EXPECT_EQ(k.temporaries, CountOf(src, "const double t"));
  EXPECT_GT(k.ops.div, 0);
  EXPECT_GT(k.ops.select, 0);
  // Manifest lists each division with its temporary and reason.
  EXPECT_NE(k.manifest_json.find("\"kind\": \"bounded\", \"text\": \"2 + cos >= 1\""), std::string::npos);
  EXPECT_NE(k.manifest_json.find("\"kind\": \"guarded\", \"text\": \"product audited as a whole\""),
            std::string::npos);
  EXPECT_NE(k.manifest_json.find("\"elements\": [\"alpha\", \"beta\", \"gamma\"]"), std::string::npos);
  EXPECT_EQ(CountOf(k.manifest_json, "\"temporary\": \"t"), k.ops.div);
}

// When the angles are every element of one argument, the batch reads that
// argument in place, each sine by its element's index.
TEST(symbolic_kernel, AnglesOfAWholeArgumentAreReadInPlace) {
  const Expr a = Expr::Symbol("inplace_a"), b = Expr::Symbol("inplace_b"), c = Expr::Symbol("inplace_c");
  KernelSpec spec;
  spec.name = "InPlace";
  spec.ns = "bipedgen::symbolic_test";
  spec.generator = "kernel_test";
  spec.arguments = {{"q", {a, b}, {}, ""}, {"p", {c}, {}, ""}};
  spec.outputs = {{"y", sin(b) + c * cos(a), ""}};
  const std::string src = Emit(spec, {}).source;
  EXPECT_EQ(CountOf(src, "bipedgen_kernel_sincos<2>(q, bipedgen_sin, bipedgen_cos);"), 1);
  EXPECT_EQ(CountOf(src, "bipedgen_angle"), 0);
  EXPECT_EQ(CountOf(src, "= bipedgen_sin[1];"), 1);  // sin(q[1])
  EXPECT_EQ(CountOf(src, "= bipedgen_cos[0];"), 1);  // cos(q[0])
  // An angle of another argument too: the batch gets its own copy, slots in order of first use.
  spec.outputs = {{"y", sin(b) + cos(a) * sin(c), ""}};
  const std::string mixed = Emit(spec, {}).source;
  EXPECT_EQ(CountOf(mixed, "bipedgen_kernel_sincos<3>(bipedgen_angle, bipedgen_sin, bipedgen_cos);"), 1);
}

// The scalar type as an emitter option: the same program printed in float,
// with float literals, the float math, float batch entry points, and a
// manifest of its own type. The double emission of the same spec is the
// reference for what must not change but the type.
TEST(symbolic_kernel, FloatEmissionIsTheSameProgramInFloat) {
  EmitOptions options;
  options.include_prefix = "gen/";
  options.batch = true;
  KernelSpec spec = testing::MakeTrigKernel(false);
  const EmittedKernel d = Emit(spec, options);
  spec.scalar = ScalarType::kFloat;
  const EmittedKernel f = Emit(spec, options);
  EXPECT_NE(f.header.find("void SymTestTrig(const float* q, const float* p, float* out) noexcept;"), std::string::npos);
  EXPECT_NE(f.header.find("void SymTestTrigBatch(int n, const float* q, const float* p, float* out) noexcept;"),
            std::string::npos);
  EXPECT_EQ(CountOf(f.source, "double"), 0);
  EXPECT_EQ(CountOf(f.header, "double"), 0);
  EXPECT_EQ(CountOf(f.source, "const float bipedgen_angle[4] = {q[0], q[1], q[2], p[0]};"), 1);
  EXPECT_NE(f.source.find("0.1f * "), std::string::npos);
  EXPECT_NE(f.source.find("out[6] = 2.5f;"), std::string::npos);
  EXPECT_NE(f.source.find("= 1.0f / t"), std::string::npos);
  EXPECT_NE(f.source.find("float bipedgen_out["), std::string::npos);  // the batch's scalar fallback
  // Every literal is f-suffixed: no double constant is left to promote a float expression.
  const std::regex literal(R"((^|[^\w.])([0-9]+\.[0-9]*(e[+-]?[0-9]+)?|[0-9]+e[+-]?[0-9]+)(f?))");
  int literals = 0;
  for (auto it = std::sregex_iterator(f.source.begin(), f.source.end(), literal); it != std::sregex_iterator(); ++it) {
    ++literals;
    EXPECT_EQ((*it)[4], "f") << (*it)[0];
  }
  EXPECT_GT(literals, 10);
  // Line for line the double source with the type and literals changed: the same instructions.
  EXPECT_EQ(CountOf(f.source, "const float t"), CountOf(d.source, "const double t"));
  EXPECT_EQ(f.temporaries, d.temporaries);
  EXPECT_EQ(f.ops, d.ops);
  EXPECT_EQ(f.max_live, d.max_live);
  // Each manifest states its scalar type and that type's bytes only.
  EXPECT_NE(d.manifest_json.find("\"scalar\": \"double\""), std::string::npos);
  EXPECT_NE(f.manifest_json.find("\"scalar\": \"float\""), std::string::npos);
  EXPECT_NE(d.manifest_json.find(Numbered("\"max_live_bytes_double\": ", static_cast<std::size_t>(8 * d.max_live)) + "}"), std::string::npos);
  EXPECT_NE(f.manifest_json.find(Numbered("\"max_live_bytes_float\": ", static_cast<std::size_t>(4 * f.max_live)) + "}"), std::string::npos);
  EXPECT_EQ(d.manifest_json.find("max_live_bytes_float"), std::string::npos);
  EXPECT_EQ(f.manifest_json.find("max_live_bytes_double"), std::string::npos);
  // The float kernels' header: float built-ins and vectors, the C library's
  // sinf and cosf in place of the double reduction.
  const std::string math = KernelMathHeader("symbolic_kernel_gen", {}, ScalarType::kFloat);
  EXPECT_NE(math.find("#define BIPEDGEN_MATH(fn) __builtin_##fn##f\n"), std::string::npos);
  EXPECT_NE(math.find("inline void bipedgen_kernel_sincos(const float* x, float* s, float* c) noexcept {"),
            std::string::npos);
  EXPECT_NE(math.find("typedef float bipedgen_v __attribute__((vector_size(4 * sizeof(float))));"), std::string::npos);
  EXPECT_NE(math.find("void bipedgen_kernel_vsincos("), std::string::npos);
  EXPECT_EQ(math.find("bipedgen_sin_kernel"), std::string::npos);
  EXPECT_EQ(math.find("double*"), std::string::npos);
  EXPECT_NE(math, KernelMathHeader("symbolic_kernel_gen"));
}

// A float literal is the correctly rounded float of the constant: of the
// rational the engine reads a double as, in exact integer arithmetic.
TEST(symbolic_kernel, FloatLiteralsAreCorrectlyRounded) {
  EXPECT_EQ(FormatLiteral(0.1, ScalarType::kFloat), "0.1f");
  EXPECT_EQ(FormatLiteral(2.0, ScalarType::kFloat), "2.0f");
  EXPECT_EQ(FormatLiteral(-9.81, ScalarType::kFloat), "-9.81f");
  EXPECT_EQ(FormatLiteral(1.0 / 3.0, ScalarType::kFloat), "0.33333334f");
  EXPECT_EQ(FormatLiteral(1e-20, ScalarType::kFloat), "1e-20f");
  EXPECT_EQ(FormatLiteral(0.0, ScalarType::kFloat), "0.0f");
  EXPECT_EQ(FormatLiteral(0.1, ScalarType::kDouble), FormatDouble(0.1));
  EXPECT_EQ(std::stof(FormatFloat(0.33333334f)), 0.33333334f);
  // Ties to even, and no double rounding: 2^60 + 2^36 + 1 is just above the
  // midpoint of two floats, but its double is the midpoint itself, which the
  // conversion rounds down to the even float.
  const std::int64_t above_midpoint = (std::int64_t{1} << 60) + (std::int64_t{1} << 36) + 1;
  EXPECT_EQ(RoundedFloat(above_midpoint, 1), std::ldexp(1.0f, 60) + std::ldexp(1.0f, 37));
  EXPECT_EQ(static_cast<float>(static_cast<double>(above_midpoint)), std::ldexp(1.0f, 60));
  EXPECT_EQ(RoundedFloat((1 << 24) + 1, 1), 16777216.0f);
  EXPECT_EQ(RoundedFloat((1 << 24) + 3, 1), 16777220.0f);
  EXPECT_EQ(RoundedFloat(-1, 3), -1.0f / 3.0f);
  EXPECT_EQ(RoundedFloat(1, std::int64_t{1} << 62), std::ldexp(1.0f, -62));
  // IEEE float division is correctly rounded: the reference for operands that are floats.
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::int64_t> num(-(1 << 24), 1 << 24), den(1, 1 << 24);
  for (int i = 0; i < 100000; ++i) {
    const std::int64_t p = num(rng), q = den(rng);
    ASSERT_EQ(RoundedFloat(p, q), static_cast<float>(p) / static_cast<float>(q)) << p << "/" << q;
  }
  // Decimal constants: the float nearest the decimal, as the compiler reads "0.062f".
  for (const char* text : {"0.062", "0.363", "0.013", "0.171", "0.103", "0.092", "0.101", "9.81", "0.001"})
    EXPECT_EQ(FloatOf(std::stod(text)), std::stof(text)) << text;
  // Constants float cannot hold throw rather than change the kernel.
  EXPECT_THROW(FormatLiteral(1e300, ScalarType::kFloat), std::invalid_argument);
  EXPECT_THROW(FormatLiteral(1e-300, ScalarType::kFloat), std::invalid_argument);
}

TEST(symbolic_kernel, TemplateFormUsesScalarConstants) {
  EmitOptions options;
  options.header_only_template = true;
  EmittedKernel k = Emit(testing::MakeMechTemplateKernel(false), options);
  EXPECT_TRUE(k.source.empty());
  EXPECT_NE(k.header.find("template <typename Scalar>\ninline void SymTestMechT(const Scalar* q"), std::string::npos);
  EXPECT_NE(k.header.find("Scalar(9.81)"), std::string::npos);
  EXPECT_NE(k.header.find("#include <cmath>"), std::string::npos);
  EXPECT_EQ(k.header.find("double"), std::string::npos);
}

TEST(symbolic_kernel, UnauditedDivisionThrowsNamingTheDenominator) {
  Expr x = Expr::Symbol("audit_x"), y = Expr::Symbol("audit_y");
  KernelSpec spec;
  spec.name = "Unaudited";
  spec.arguments = {{"v", {x, y}, {}, ""}};
  spec.outputs = {{"q", x / (y + 2), ""}};
  try {
    Emit(spec);
    ADD_FAILURE() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'audit_y + 2'"), std::string::npos) << e.what();
  }
  spec.denominators.emplace(y + 2, DivisionReason{DivisionReason::Kind::kBounded, "y >= 0"});
  EXPECT_NO_THROW(Emit(spec));
  // Division by a constant needs no audit (it is a multiplication).
  spec.outputs = {{"q", x / 4, ""}};
  spec.denominators.clear();
  EmittedKernel k = Emit(spec);
  EXPECT_EQ(k.ops.div, 0);
  EXPECT_NE(k.source.find("0.25 * v[0]"), std::string::npos);
}

TEST(symbolic_kernel, MalformedSpecsThrow) {
  Expr x = Expr::Symbol("spec_x"), y = Expr::Symbol("spec_y");
  KernelSpec spec;
  spec.name = "Bad";
  spec.arguments = {{"v", {x}, {}, ""}};
  spec.outputs = {{"q", x + y, ""}};
  EXPECT_THROW(Schedule(spec), std::invalid_argument);  // y is not an argument
  spec.outputs = {{"q", x, ""}};
  spec.name = "not an identifier";
  EXPECT_THROW(Schedule(spec), std::invalid_argument);
  spec.name = "Bad";
  spec.arguments = {{"v", {x}, {}, ""}, {"w", {x}, {}, ""}};
  EXPECT_THROW(Schedule(spec), std::invalid_argument);  // x twice
  spec.arguments = {{"v", {x}, {"a", "b"}, ""}};
  EXPECT_THROW(Schedule(spec), std::invalid_argument);  // element names size
}

TEST(symbolic_kernel, LongChainDifferentiatesAndEmits) {
  auto start = std::chrono::steady_clock::now();
  Expr x = Expr::Symbol("chain_x");
  Expr f = x;
  for (int i = 0; i < 1000; ++i) f = (i % 2 ? sin(f) : cos(f)) * (x + Expr(i % 5 + 1));
  Expr d = Differentiate(f, x);
  auto built = std::chrono::steady_clock::now();
  KernelSpec spec;
  spec.name = "Chain";
  spec.arguments = {{"x", {x}, {}, ""}};
  spec.outputs = {{"f", f, ""}, {"df", d, ""}};
  EmittedKernel k = Emit(spec);
  auto emitted = std::chrono::steady_clock::now();
  EXPECT_GT(k.temporaries, 2000);
  EXPECT_LT(k.temporaries, 20000);
  Program p = Schedule(spec);
  std::vector<std::vector<double>> args = {{0.3}};
  auto v = Interpret(p, args);
  auto e = Evaluate(std::vector<Expr>{f, d}, Environment<double>{{x, 0.3}});
  ExpectRelativeNear(v[0], e[0], 1e-9, "chain f");
  ExpectRelativeNear(v[1], e[1], 1e-9, "chain df");
  using ms = std::chrono::duration<double, std::milli>;
  std::printf("[ timing   ] 1000-link chain: build+differentiate %.2f ms, emit %.2f ms, %d temporaries, %d ops\n",
              ms(built - start).count(), ms(emitted - built).count(), k.temporaries, k.ops.total_arithmetic());
}

TEST(symbolic_kernel, HelpersFormatting) {
  EXPECT_EQ(FormatDouble(2.0), "2.0");
  EXPECT_EQ(FormatDouble(0.1), "0.1");
  EXPECT_EQ(FormatDouble(-0.25), "-0.25");
  EXPECT_EQ(FormatDouble(1e-20), "1e-20");
  EXPECT_EQ(std::stod(FormatDouble(1.0 / 3.0)), 1.0 / 3.0);
  EXPECT_EQ(SnakeCase("ZmpLeftSupport"), "zmp_left_support");
  EXPECT_EQ(SnakeCase("SymTestMechT"), "sym_test_mech_t");
  EXPECT_EQ(SnakeCase("CoMJacobian"), "co_m_jacobian");
  EXPECT_EQ(Fnv1a64(""), 0xcbf29ce484222325ULL);
}

}  // namespace
}  // namespace bipedgen::symbolic
