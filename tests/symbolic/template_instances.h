// Non-template entry points to the header-only template kernel, instantiated
// for double and float in a C++17, exception-free, RTTI-free translation unit.
#pragma once

namespace bipedgen::symbolic::testing {

void MechTemplateDouble(const double* q, const double* qd, const double* qdd, double* out);
void MechTemplateFloat(const float* q, const float* qd, const float* qdd, float* out);

}  // namespace bipedgen::symbolic::testing
