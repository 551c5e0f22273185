// Build-time generator for the emission tests: writes the test kernels (and
// the kernel_math.h their sources include) into the directory given as argv[1]. With --shuffled the same kernels are built
// in a different construction order (in this fresh process, so node ids
// differ from any other run); the tests require byte-identical output.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

#include <bipedgen/derive/symbolic/kernel.h>
#include "test_kernels.h"

namespace {

bool Write(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  return static_cast<bool>(out);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace bipedgen::symbolic;
  if (argc < 2) {
    std::cerr << "usage: symbolic_kernel_gen <out-dir> [--shuffled]\n";
    return 2;
  }
  std::string dir = argv[1];
  bool shuffled = argc > 2 && std::string(argv[2]) == "--shuffled";
  EmitOptions options;
  options.include_prefix = "gen/";
  EmitOptions tmpl = options;
  tmpl.header_only_template = true;
  struct Job {
    KernelSpec spec;
    EmitOptions options;
  };
  Job jobs[] = {{testing::MakeTrigKernel(shuffled), options},
                {testing::MakeMechKernel(shuffled), options},
                {testing::MakeMechTemplateKernel(shuffled), tmpl}};
  // The sources include gen/kernel_math.h: written once beside them.
  if (!Write(dir + "/" + std::string(kKernelMathHeaderName), KernelMathHeader(jobs[0].spec.generator))) {
    std::cerr << "symbolic_kernel_gen: cannot write into " << dir << "\n";
    return 1;
  }
  for (const Job& job : jobs) {
    EmittedKernel k = Emit(job.spec, job.options);
    std::string stem = dir + "/" + SnakeCase(job.spec.name);
    bool ok = Write(dir + "/" + k.header_name, k.header) && Write(stem + ".json", k.manifest_json);
    if (!k.source_name.empty()) ok = ok && Write(dir + "/" + k.source_name, k.source);
    if (!ok) {
      std::cerr << "symbolic_kernel_gen: cannot write into " << dir << "\n";
      return 1;
    }
  }
  return 0;
}
