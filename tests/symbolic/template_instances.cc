#include "template_instances.h"

#include "gen/sym_test_mech_t.h"

namespace bipedgen::symbolic::testing {

void MechTemplateDouble(const double* q, const double* qd, const double* qdd, double* out) {
  bipedgen::symbolic_test::SymTestMechT<double>(q, qd, qdd, out);
}

void MechTemplateFloat(const float* q, const float* qd, const float* qdd, float* out) {
  bipedgen::symbolic_test::SymTestMechT<float>(q, qd, qdd, out);
}

}  // namespace bipedgen::symbolic::testing
