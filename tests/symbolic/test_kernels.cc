#include "test_kernels.h"

#include <algorithm>
#include <string>
#include <vector>

#include <bipedgen/derive/symbolic/differentiate.h>

namespace bipedgen::symbolic::testing {
namespace {

// s followed by i (a helper: "s" + std::to_string(i) trips GCC 12's -Wrestrict).
inline std::string Numbered(const char* s, std::size_t i) {
  std::string out = s;
  out += std::to_string(i);
  return out;
}


// Binary operations whose operand order flips when shuffled.
struct Builder {
  bool shuffled;
  Expr Add(Expr a, Expr b) const { return shuffled ? b + a : a + b; }
  Expr Mul(Expr a, Expr b) const { return shuffled ? b * a : a * b; }
};

void MakeDecoys() {
  // Nodes created before the kernel's own, so its ids are shifted and
  // interleaved differently.
  Expr d = Expr::Symbol("decoy_a");
  for (int i = 0; i < 50; ++i) d = sin(d) * Expr::Symbol(Numbered("decoy_", i)) + Expr(i);
  (void)Expr::Symbol("kb0");
  (void)Expr::Symbol("ka2");
  (void)cos(Expr::Symbol("ka2"));
  (void)(Expr(3) + sin(Expr::Symbol("kb0")));
}

}  // namespace

KernelSpec MakeTrigKernel(bool shuffled) {
  Builder m{shuffled};
  if (shuffled) MakeDecoys();
  std::vector<Expr> sym(4);
  const char* names[4] = {"ka0", "ka1", "ka2", "kb0"};
  for (int i = 0; i < 4; ++i) {
    int k = shuffled ? 3 - i : i;
    sym[static_cast<std::size_t>(k)] = Expr::Symbol(names[k]);
  }
  Expr a0 = sym[0], a1 = sym[1], a2 = sym[2], b0 = sym[3];
  using Make = Expr (*)(const Builder&, Expr, Expr, Expr, Expr);
  std::vector<Make> outputs = {
      [](const Builder& m, Expr a0, Expr a1, Expr, Expr) {
        return m.Add(m.Mul(sin(a0), cos(a0)), square(sin(a1)));
      },
      [](const Builder& m, Expr a0, Expr a1, Expr a2, Expr) {
        return m.Add(m.Add(pow(a0, 3), -2 * pow(a1, 2)), pow(a2, -2));
      },
      [](const Builder& m, Expr a0, Expr a1, Expr, Expr b0) {
        return m.Mul(sqrt(m.Add(Expr(1), square(a0))), abs(m.Add(a1, -b0)));
      },
      [](const Builder& m, Expr a0, Expr a1, Expr a2, Expr b0) {
        return select(less(a0, b0), a1 / m.Add(Expr(2), cos(a2)), -a2);
      },
      [](const Builder& m, Expr a0, Expr, Expr, Expr b0) { return -m.Mul(a0, b0); },
      [](const Builder&, Expr, Expr a1, Expr, Expr) { return a1 - 3; },
      [](const Builder&, Expr, Expr, Expr, Expr) { return Expr(2.5); },
      [](const Builder&, Expr, Expr, Expr, Expr b0) { return b0; },
      [](const Builder& m, Expr a0, Expr a1, Expr a2, Expr b0) {
        return m.Add(a0, a1) / m.Mul(a2, m.Add(Expr(3), sin(b0)));
      },
      [](const Builder& m, Expr a0, Expr a1, Expr a2, Expr) {
        // x^5 and x^4 share x^2 and x^4; 0.1 prints as a double literal.
        return m.Add(m.Mul(Expr(0.1), pow(a0, 5)), m.Mul(pow(a0, 4), a1)) - m.Mul(cos(a0), a2);
      },
  };
  std::vector<Expr> values(outputs.size());
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    std::size_t k = shuffled ? outputs.size() - 1 - i : i;
    values[k] = outputs[k](m, a0, a1, a2, b0);
  }
  KernelSpec spec;
  spec.name = "SymTestTrig";
  spec.ns = "bipedgen::symbolic_test";
  spec.doc = "Test kernel: trigonometric pairs, powers, guarded and bounded divisions.";
  spec.generator = "symbolic_kernel_gen";
  spec.regenerate = "cmake --build <build> --target symbolic_tests";
  spec.arguments = {{"q", {a0, a1, a2}, {"alpha", "beta", "gamma"}, "three angles (rad)"},
                    {"p", {b0}, {}, "one parameter"}};
  for (std::size_t i = 0; i < values.size(); ++i) {
    spec.outputs.push_back({Numbered("o", i), values[i], Numbered("output ", i)});
  }
  spec.denominators.emplace(a2, DivisionReason{DivisionReason::Kind::kBounded, "gamma in [0.5, 2] by contract"});
  spec.denominators.emplace(Expr(2) + cos(a2), DivisionReason{DivisionReason::Kind::kBounded, "2 + cos >= 1"});
  spec.denominators.emplace(a2 * (3 + sin(b0)),
                            DivisionReason{DivisionReason::Kind::kGuarded, "product audited as a whole"});
  return spec;
}

namespace {

KernelSpec Mech(bool shuffled, const char* name) {
  Builder m{shuffled};
  if (shuffled) MakeDecoys();
  const char* names[6] = {"mth1", "mth2", "mth1d", "mth2d", "mth1dd", "mth2dd"};
  std::vector<Expr> s(6);
  for (int i = 0; i < 6; ++i) {
    int k = shuffled ? 5 - i : i;
    s[static_cast<std::size_t>(k)] = Expr::Symbol(names[k]);
  }
  RateMap rates{{s[0], s[2]}, {s[1], s[3]}, {s[2], s[4]}, {s[3], s[5]}};
  const double l1 = 0.4, l2 = 0.35, m1 = 2.0, m2 = 1.5, g = 9.81;
  Expr th12 = m.Add(s[0], s[1]);
  Expr x1 = m.Mul(Expr(l1), sin(s[0])), z1 = m.Mul(Expr(l1), cos(s[0]));
  Expr x2 = m.Add(x1, m.Mul(Expr(l2), sin(th12))), z2 = m.Add(z1, m.Mul(Expr(l2), cos(th12)));
  std::vector<Expr> pos = shuffled ? std::vector<Expr>{z2, x2, z1, x1} : std::vector<Expr>{x1, z1, x2, z2};
  auto vel = TimeDerivative(pos, rates);
  auto acc = TimeDerivative(vel, rates);
  if (shuffled) {
    std::reverse(vel.begin(), vel.end());
    std::reverse(acc.begin(), acc.end());
  }
  Expr xdd1 = acc[0], zdd1 = acc[1], xdd2 = acc[2], zdd2 = acc[3];
  Expr fz = m.Add(m.Mul(Expr(m1), m.Add(zdd1, Expr(g))), m.Mul(Expr(m2), m.Add(zdd2, Expr(g))));
  Expr moment = m.Add(m.Mul(Expr(m1), x1 * (zdd1 + g) - z1 * xdd1), m.Mul(Expr(m2), x2 * (zdd2 + g) - z2 * xdd2));
  KernelSpec spec;
  spec.name = name;
  spec.ns = "bipedgen::symbolic_test";
  spec.doc = "Test kernel: a planar two-link chain and its ZMP.\nSecond paragraph line.";
  spec.generator = "symbolic_kernel_gen";
  spec.arguments = {{"q", {s[0], s[1]}, {}, "joint angles (rad)"},
                    {"qd", {s[2], s[3]}, {}, "joint rates (rad/s)"},
                    {"qdd", {s[4], s[5]}, {}, "joint accelerations (rad/s^2)"}};
  spec.outputs = {{"zmp_x", moment / fz, "ZMP x (m)"},
                  {"force_z", fz, "vertical force (N)"},
                  {"com_x", (m1 * x1 + m2 * x2) / (m1 + m2), "centre of mass x (m)"},
                  {"vel_x2", vel[2], "tip velocity x (m/s)"}};
  spec.denominators.emplace(fz, DivisionReason{DivisionReason::Kind::kBounded, "vertical force > 0 in stance"});
  return spec;
}

}  // namespace

KernelSpec MakeMechKernel(bool shuffled) { return Mech(shuffled, "SymTestMech"); }
KernelSpec MakeMechTemplateKernel(bool shuffled) { return Mech(shuffled, "SymTestMechT"); }

}  // namespace bipedgen::symbolic::testing
