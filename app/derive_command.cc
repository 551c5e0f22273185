#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <optional>
#include <utility>
#include <vector>

#include <bipedgen/app/commands.h>
#include <bipedgen/app/output_files.h>
#include <bipedgen/derive/biped/paper.h>
#include <bipedgen/derive/generate.h>
#include <bipedgen/derive/package.h>
#include <bipedgen/derive/symbolic/graph.h>
#include <bipedgen/model/input_error.h>
#include <bipedgen/model/input_text.h>
#include <bipedgen/model/robot_loader.h>

namespace bipedgen::app {

namespace {

// --scalar, checked before the robot is read or anything derived.
symbolic::ScalarType ScalarOption(const CommonOptions& common, const DeriveOptions& options) {
  if (options.scalar != "double" && options.scalar != "float")
    throw InputError({.what = "unknown scalar type for the kernels",
                      .where = "--scalar",
                      .expected = "double or float",
                      .got = QuoteForMessage(options.scalar),
                      .hint = "bipedgen derive --scalar float --out <folder> for float kernels"});
  if (options.scalar == "float" && common.out == "generated")
    throw InputError({.what = "no output folder for the float kernels",
                      .where = "--out",
                      .expected = "--out DIR with --scalar float",
                      .got = "the default, generated/ (the shipped double kernels)",
                      .hint = "bipedgen derive --scalar float --out <folder>"});
  return options.scalar == "float" ? symbolic::ScalarType::kFloat : symbolic::ScalarType::kDouble;
}

}  // namespace

ExitCode RunDerive(const CommonOptions& common, const DeriveOptions& options) {
  const symbolic::ScalarType scalar = ScalarOption(common, options);
  const model::RobotModel robot = model::LoadRobot(common.robot, common.roles);
  // Every expression of this derivation (kernels and comparison) lives in it.
  symbolic::Graph graph;
  symbolic::GraphScope scope(graph);
  const biped::BipedDerivation derivation =
      biped::DeriveBiped(robot, model::ParseInertiaModel(common.inertia, "--inertia"));
  if (!common.quiet)
    for (const std::string& w : derivation.parameters.inertia_warnings)
      std::fprintf(stderr, "bipedgen: warning: %s\n", w.c_str());
  // The paper's robot fills the repository's generated/; any other robot gets
  // its kernels as a CMake package of their own (derive/package.h).
  const bool package = !derivation.parameters.paper_layout;
  if (options.bench_kernels) {
    if (package)
      throw InputError({.what = "--bench-kernels is for the paper's robot",
                        .where = "--bench-kernels",
                        .expected = "the paper's joint layout and mirror-image legs (docs/benchmarks.md)",
                        .got = "robot '" + robot.name + "' (" + common.robot + ")",
                        .hint = "leave --bench-kernels out to emit this robot's kernel package"});
    // The product's folder (its kernel_math.h, its --check) is not theirs.
    if (!options.check &&
        (common.out == "generated" || std::filesystem::exists(std::filesystem::path(common.out) / "biped_kernels.h")))
      throw InputError({.what = "--bench-kernels does not write into the product's kernel folder",
                        .where = "--out " + common.out,
                        .expected = "a folder of its own for the benchmark's kernels",
                        .got = common.out == "generated" ? "the default, generated/" : "a folder with biped_kernels.h",
                        .hint = "bipedgen derive --bench-kernels --out <folder>"});
    if (scalar != symbolic::ScalarType::kDouble)
      throw InputError({.what = "--bench-kernels are emitted in double",
                        .where = "--scalar " + options.scalar,
                        .expected = "--bench-kernels without --scalar float (the outside comparison is in double)",
                        .got = "--bench-kernels --scalar float",
                        .hint = "bipedgen derive --scalar float --out <folder> for the product's kernels in float"});
  }
  derive::Generated gen = derive::EmitKernels(
      robot, derivation, options.bench_kernels ? derive::KernelSet::kBench : derive::KernelSet::kProduct, scalar);
  if (package) {
    if (common.out == "generated")
      throw InputError({.what = "no output folder for this robot's kernel package",
                        .where = "--out",
                        .expected = "--out DIR for a robot other than the paper's",
                        .got = "the default, generated/ (the paper's robot's kernels)",
                        .hint = "bipedgen derive --robot " + common.robot + " --out <folder>"});
    if (scalar != symbolic::ScalarType::kDouble)
      throw InputError({.what = "--scalar float is for the paper's robot",
                        .where = "--scalar",
                        .expected = "the paper's joint layout (a robot package is emitted in double)",
                        .got = "robot '" + robot.name + "' (" + common.robot + ")",
                        .hint = "leave --scalar out"});
    if (!options.compare_paper.empty())
      throw InputError({.what = "--compare-paper is for the paper's robot",
                        .where = "--compare-paper " + options.compare_paper,
                        .expected = "the paper's joint layout and mirror-image legs (docs/derivation.md)",
                        .got = "robot '" + robot.name + "' (" + common.robot + ")",
                        .hint = "leave --compare-paper out"});
    gen.files = derive::PackageFiles(robot, std::move(gen.files));
  }

  if (options.check) {
    const derive::Staleness s = derive::CompareWithFolder(gen, common.out);
    if (!s.stale()) {
      if (!common.quiet)
        std::printf("%s is up to date: %zu files in %s\n",
                    package ? "the package" : options.bench_kernels ? "the benchmark's kernels" : "generated/",
                    gen.files.size(), common.out.c_str());
      return ExitCode::kOk;
    }
    std::fprintf(stderr, "bipedgen: %s is stale against the derivation for %s\n", common.out.c_str(),
                 common.robot.c_str());
    for (const auto& f : s.missing) std::fprintf(stderr, "  missing:   %s\n", f.c_str());
    for (const auto& f : s.differing) std::fprintf(stderr, "  differs:   %s\n", f.c_str());
    for (const auto& f : s.extra) std::fprintf(stderr, "  not made by the derivation: %s\n", f.c_str());
    std::fprintf(stderr, "  hint: run 'bipedgen derive%s%s%s --out %s' and commit the result\n",
                 options.bench_kernels ? " --bench-kernels" : "", common.inertia == "rigid" ? " --inertia rigid" : "",
                 scalar == symbolic::ScalarType::kFloat ? " --scalar float" : "", common.out.c_str());
    return ExitCode::kStale;
  }

  // Every input is read, and every output computed, before anything is
  // written: a failure (a missing gait for the comparison) leaves no kernels
  // behind. The kernels and the comparison are then committed as one set, none
  // of them over an input (the gait too, when the comparison reads it).
  std::vector<std::filesystem::path> inputs = {robot.urdf_path, robot.roles_path};
  std::optional<biped::PaperComparison> cmp;
  if (!options.compare_paper.empty()) {
    cmp = biped::ComparePaper(derivation, robot, options.walk ? options.walk(common) : biped::WalkSamples{});
    if (options.walk) inputs.push_back(common.gait);
  }
  OutputSet out(common.out, inputs, OutputFolder::kReplaceRun);
  for (derive::GeneratedFile& f : gen.files) out.Add(f.path, std::move(f.content));  // written once, not copied
  if (cmp) out.AddFile(options.compare_paper, cmp->markdown);
  out.Commit();
  if (cmp && !common.quiet) {
    int disagreements = 0;
    for (const auto& r : cmp->rows) disagreements += r.agrees ? 0 : 1;
    std::printf("compared %zu printed equations with the derivation: %d disagree; wrote %s\n", cmp->rows.size(),
                disagreements, options.compare_paper.c_str());
  }
  if (!common.quiet) {
    std::printf("derived and emitted %zu kernels for %s (emission %.1f ms)\n", gen.kernels.size(), robot.name.c_str(),
                gen.emit_seconds * 1e3);
    for (const derive::KernelSummary& k : gen.kernels)
      std::printf("  %-22s %3d outputs %5d arithmetic ops %3d divisions %4d temporaries\n", k.name.c_str(), k.outputs,
                  k.ops.total_arithmetic(), k.divisions, k.temporaries);
    std::printf("wrote  %zu files to %s\n", gen.files.size(), common.out.c_str());
    if (package)
      std::printf("CMake package %s: add_subdirectory(%s) or find_package(%s) once installed\n",
                  derive::PackageName(robot).c_str(), common.out.c_str(), derive::PackageName(robot).c_str());
  }
  return ExitCode::kOk;
}

}  // namespace bipedgen::app
