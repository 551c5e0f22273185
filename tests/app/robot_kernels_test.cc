// The kernel loader (app/robot_kernels.h): the shipped kernels for the paper's
// robot; the G1's and the igus's packages compiled, loaded and checked against
// the engine's interpreter; the cache's hits, its rebuild of a corrupted entry,
// and its errors. The robots' kernels are compiled once per build tree into the
// cache every test shares ($BIPEDGEN_KERNEL_CACHE, set by ctest); the tests that
// need a compile of their own use a fresh folder and the smaller robot.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <array>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <bipedgen/app/kernel_cache.h>
#include <bipedgen/app/kernel_compiler.h>
#include <bipedgen/app/robot_kernels.h>
#include <bipedgen/generated/biped_kernels.h>
#include <bipedgen/model/input_error.h>
#include <bipedgen/model/robot_loader.h>
#include "tests/app/kernel_set_outputs.h"
#include "tests/support/temp_dir.h"
#include "tests/support/thrown_what.h"

namespace bipedgen::app {
namespace {

namespace fs = std::filesystem;
using test_support::InterpretedKernels;
using test_support::KernelOutputs;

constexpr double kTol = 1e-12;
constexpr int kSamples = 11;  // two SIMD blocks of four and three one by one

model::RobotModel Robot(const std::string& stem) {
  return model::LoadRobot(std::string(BIPEDGEN_SOURCE_DIR) + "/robots/" + stem + ".urdf");
}

// The cache the whole test run shares (the build tree's), else the test's own.
KernelCacheOptions Shared() {
  const char* env = std::getenv("BIPEDGEN_KERNEL_CACHE");
  return {.folder = env != nullptr && *env ? fs::path(env) : fs::path(BIPEDGEN_TEST_KERNEL_CACHE), .compiler = {}};
}

// What a test folder holds besides the cache's lock: entries and temporaries.
std::vector<std::string> EntriesIn(const fs::path& cache) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(cache, ec))
    if (e.path().filename() != ".lock") names.push_back(e.path().filename().string());
  return names;
}

using test_support::ThrownWhat;

// Largest difference over every output, scaled by max(1, |reference|).
double WorstDifference(const std::vector<double>& got, const std::vector<double>& ref) {
  double most = got.size() == ref.size() ? 0.0 : 1e300;
  for (std::size_t i = 0; i < std::min(got.size(), ref.size()); ++i)
    most = std::max(most, std::abs(got[i] - ref[i]) / std::max(1.0, std::abs(ref[i])));
  return most;
}

bool BitIdentical(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(RobotKernels, ThePapersRobotGetsTheShippedKernelsAndCompilesNothing) {
  const fs::path cache = fs::temp_directory_path() / ("bipedgen_loader_paper_" + std::to_string(::getpid()));
  const LoadedKernels k = LoadRobotKernels(Robot("trojnacki2011"), {.folder = cache, .compiler = "/nonexistent"});
  namespace g = bipedgen::kernels;
  EXPECT_EQ(k.set.balance[0], &g::BalanceLeft);
  EXPECT_EQ(k.set.balance[1], &g::BalanceRight);
  EXPECT_EQ(k.set.balance_batch[0], &g::BalanceLeftBatch);
  EXPECT_EQ(k.set.balance_batch[1], &g::BalanceRightBatch);
  EXPECT_EQ(k.set.zmp_sensitivity_batch[0], &g::ZmpSensitivityLeftBatch);
  EXPECT_EQ(k.set.zmp_sensitivity_batch[1], &g::ZmpSensitivityRightBatch);
  EXPECT_EQ(k.set.joint_torques_batch[0], &g::JointTorquesLeftBatch);
  EXPECT_EQ(k.set.joint_torques_batch[1], &g::JointTorquesRightBatch);
  EXPECT_EQ(k.set.skeleton_batch, &g::SkeletonBatch);
  EXPECT_EQ(k.set.leg_kinematics, &g::LegKinematics);
  EXPECT_EQ(k.set.num_params(), g::kNumParameters);
  EXPECT_EQ(k.set.origin, "shipped");
  EXPECT_FALSE(k.compiled);
  EXPECT_TRUE(k.folder.empty());
  EXPECT_FALSE(fs::exists(cache));  // nothing derived, written or compiled
  // Its segments have no inertia tensors: rigid bodies are its point masses.
  const LoadedKernels rigid =
      LoadRobotKernels(Robot("trojnacki2011"), {.folder = cache, .compiler = "/nonexistent"}, model::InertiaModel::kRigid);
  EXPECT_EQ(rigid.set.balance[0], &g::BalanceLeft);
  EXPECT_TRUE(rigid.warnings.empty());
  EXPECT_FALSE(fs::exists(cache));
}

// The loaded kernels against the interpreter, every kernel at random states;
// Balance's batch bit-identical to its per-sample form.
void CheckAgainstInterpreter(const std::string& stem) {
  SCOPED_TRACE(stem);
  const model::RobotModel robot = Robot(stem);
  const LoadedKernels k = LoadRobotKernels(robot, Shared());
  std::printf("%s: %s in %.2f s (derive %.3f s), %s\n", stem.c_str(), k.compiled ? "compiled" : "cache hit",
              k.compile_seconds, k.derive_seconds, k.folder.c_str());
  EXPECT_EQ(k.set.origin, k.folder.string());
  EXPECT_TRUE(fs::exists(k.folder / kEntryLibrary));
  ASSERT_EQ(k.set.num_params(), 1);  // g_Z alone
  EXPECT_EQ(k.set.params[0], -9.81);
  EXPECT_EQ(k.set.gravity, -9.81);
  EXPECT_EQ(k.set.min_foot_separation, bipedgen::kernels::kMinFootSeparation);
  EXPECT_EQ(k.set.sole_depth[0], -robot.legs[0].foot.sole_center.z());
  const InterpretedKernels reference(robot);
  const auto samples = test_support::RandomSamples(robot, k.set.params, kSamples, 29);
  const KernelOutputs got = test_support::RunKernelSet(k.set, samples, reference);
  for (const auto& [name, outputs] : got) {
    if (name.ends_with("Batch")) {
      EXPECT_TRUE(BitIdentical(outputs, got.at(name.substr(0, name.size() - 5)))) << name;
      continue;
    }
    const double d = WorstDifference(outputs, reference.Run(name, samples));
    EXPECT_LT(d, kTol) << name;
    std::printf("  %-20s largest difference from the interpreter %.3g\n", name.c_str(), d);
  }
}

// Every kernel of two sets of the robot gives the same bits at kSamples random states.
void ExpectBitIdenticalOutputs(const model::RobotModel& robot, const runtime::BipedModel& a,
                               const runtime::BipedModel& b, unsigned seed) {
  const InterpretedKernels layout(robot);
  const auto samples = test_support::RandomSamples(robot, a.params, kSamples, seed);
  const KernelOutputs got_a = test_support::RunKernelSet(a, samples, layout);
  const KernelOutputs got_b = test_support::RunKernelSet(b, samples, layout);
  for (const auto& [name, outputs] : got_a) EXPECT_TRUE(BitIdentical(outputs, got_b.at(name))) << name;
}

TEST(RobotKernels, TheG1sLoadedKernelsAgreeWithTheInterpreter) { CheckAgainstInterpreter("unitree_g1_12dof"); }
TEST(RobotKernels, TheIgusLoadedKernelsAgreeWithTheInterpreter) { CheckAgainstInterpreter("igus_op"); }

TEST(RobotKernels, ASecondLoadIsACacheHitWithBitIdenticalOutputs) {
  const model::RobotModel robot = Robot("unitree_g1_12dof");
  const LoadedKernels first = LoadRobotKernels(robot, Shared());
  const LoadedKernels second = LoadRobotKernels(robot, Shared());
  EXPECT_FALSE(second.compiled);
  EXPECT_EQ(second.compile_seconds, 0.0);
  EXPECT_EQ(second.folder, first.folder);
  ExpectBitIdenticalOutputs(robot, first.set, second.set, 31);
}

// Two threads at once (each deriving in its own graph): one entry, compiled
// at most once (the other waits for the cache's lock), one library mapped.
TEST(RobotKernels, TwoThreadsLoadingAtOnceShareOneEntry) {
  const model::RobotModel robot = Robot("unitree_g1_12dof");
  std::array<LoadedKernels, 2> loaded;
  std::array<std::string, 2> errors;
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t)
    threads.emplace_back([&, t] {
      try {
        loaded[t] = LoadRobotKernels(robot, Shared());
      } catch (const std::exception& e) {
        errors[t] = e.what();
      }
    });
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(errors[0] + errors[1], "");
  EXPECT_FALSE(loaded[0].compiled && loaded[1].compiled);
  EXPECT_EQ(loaded[0].folder, loaded[1].folder);
  EXPECT_EQ(loaded[0].set.balance[0], loaded[1].set.balance[0]);  // dlopen's one mapping
}

class RobotKernelsCache : public test_support::TempDirTest {
 protected:
  RobotKernelsCache() : TempDirTest("bipedgen_loader") {}
};

// An entry whose library does not load (a crash mid-copy, a disk error) is
// rebuilt in place, not trusted. The "compiler" here links by copying the
// shared cache's igus library (and compiles nothing), so the rebuild costs no
// real compile; the digest names its entry as it would a real compiler's.
TEST_F(RobotKernelsCache, ACorruptedLibraryIsRebuilt) {
  const model::RobotModel robot = Robot("igus_op");
  const LoadedKernels good = LoadRobotKernels(robot, Shared());
  const std::string copier = Write("copying-c++", R"(#!/bin/sh
out=; shared=
while [ $# -gt 0 ]; do
  [ "$1" = -shared ] && shared=1
  [ "$1" = -o ] && out=$2
  shift
done
if [ -n "$shared" ]; then cp ')" + (good.folder / kEntryLibrary).string() +
                                                     R"(' "$out"; else : >"$out"; fi
)");
  ::chmod(copier.c_str(), 0755);
  const fs::path cache = dir_ / "cache";
  fs::path entry;
  {
    // Built, loaded and closed again: truncating a mapped library would fault.
    const LoadedKernels first = LoadRobotKernels(robot, {.folder = cache, .compiler = copier});
    ASSERT_TRUE(first.compiled);
    entry = first.folder;
  }
  std::ofstream(entry / kEntryLibrary, std::ios::binary | std::ios::trunc) << "not a shared library";
  const LoadedKernels rebuilt = LoadRobotKernels(robot, {.folder = cache, .compiler = copier});
  EXPECT_TRUE(rebuilt.compiled);
  EXPECT_EQ(rebuilt.folder, entry);
  EXPECT_EQ(EntriesIn(cache), std::vector<std::string>{entry.filename().string()});  // no temporaries left
  ExpectBitIdenticalOutputs(robot, good.set, rebuilt.set, 37);
}

TEST_F(RobotKernelsCache, AMissingCompilerIsNamedAndLeavesNoCacheFolder) {
  const fs::path cache = dir_ / "cache";
  const std::string what =
      ThrownWhat([&] { LoadRobotKernels(Robot("igus_op"), {.folder = cache, .compiler = "/nonexistent"}); });
  EXPECT_NE(what.find("no C++ compiler"), std::string::npos) << what;
  EXPECT_NE(what.find("/nonexistent"), std::string::npos) << what;
  EXPECT_FALSE(fs::exists(cache));
  // The same through $CXX.
  ::setenv("CXX", "/nonexistent/c++", 1);
  const std::string via_env =
      ThrownWhat([&] { LoadRobotKernels(Robot("igus_op"), {.folder = cache, .compiler = {}}); });
  ::unsetenv("CXX");
  EXPECT_NE(via_env.find("/nonexistent/c++"), std::string::npos) << via_env;
  EXPECT_FALSE(fs::exists(cache));
}

TEST_F(RobotKernelsCache, AFailedCompileGivesItsOutputAndTheHintAndLeavesNothing) {
  const fs::path cache = dir_ / "cache";
  const std::string silent =
      ThrownWhat([&] { LoadRobotKernels(Robot("igus_op"), {.folder = cache, .compiler = "/bin/false"}); });
  EXPECT_NE(silent.find("did not compile"), std::string::npos) << silent;
  EXPECT_NE(silent.find("exit status 1 and no output"), std::string::npos) << silent;
  EXPECT_NE(silent.find("hint: set CXX to a C++17 compiler"), std::string::npos) << silent;
  EXPECT_TRUE(EntriesIn(cache).empty());
  // A compiler that says why: its first lines are in the message.
  const std::string fake = Write("fake-c++", "#!/bin/sh\necho 'error: this compiler builds nothing' >&2\nexit 3\n");
  ::chmod(fake.c_str(), 0755);
  const std::string told = ThrownWhat([&] { LoadRobotKernels(Robot("igus_op"), {.folder = cache, .compiler = fake}); });
  EXPECT_NE(told.find("exit status 3: error: this compiler builds nothing"), std::string::npos) << told;
  EXPECT_TRUE(EntriesIn(cache).empty());
}

// A file that is not a program, though executable: exec refuses it.
TEST_F(RobotKernelsCache, ACompilerThatCannotRunIsReported) {
  const std::string junk = Write("junk-c++", "not a program\n");
  ::chmod(junk.c_str(), 0755);
  const fs::path cache = dir_ / "cache";
  const std::string what = ThrownWhat([&] { LoadRobotKernels(Robot("igus_op"), {.folder = cache, .compiler = junk}); });
  EXPECT_NE(what.find("cannot run the C++ compiler"), std::string::npos) << what;
  EXPECT_NE(what.find("Exec format error"), std::string::npos) << what;
  EXPECT_TRUE(EntriesIn(cache).empty());
}

// A "compiler" that succeeds but writes no library: the entry is not kept.
TEST_F(RobotKernelsCache, ALibraryThatDoesNotLoadIsReportedAndNotKept) {
  const std::string fake = Write("fake-c++",
                                 "#!/bin/sh\nwhile [ $# -gt 0 ]; do [ \"$1\" = -o ] && echo junk >\"$2\"; shift; done\n"
                                 "exit 0\n");
  ::chmod(fake.c_str(), 0755);
  const fs::path cache = dir_ / "cache";
  const std::string what = ThrownWhat([&] { LoadRobotKernels(Robot("igus_op"), {.folder = cache, .compiler = fake}); });
  EXPECT_NE(what.find("the compiled kernels do not load"), std::string::npos) << what;
  EXPECT_TRUE(EntriesIn(cache).empty());
}

TEST_F(RobotKernelsCache, AnUnwritableCacheFolderIsReported) {
  const fs::path file = Write("a_file", "x");
  const std::string what =
      ThrownWhat([&] { LoadRobotKernels(Robot("igus_op"), {.folder = fs::path(file) / "cache", .compiler = {}}); });
  EXPECT_NE(what.find("cannot create the kernel cache folder"), std::string::npos) << what;
  EXPECT_NE(what.find("BIPEDGEN_KERNEL_CACHE"), std::string::npos) << what;
  // Its lock file cannot be made (a folder in its place).
  fs::create_directories(dir_ / "cache" / ".lock");
  const std::string lock =
      ThrownWhat([&] { LoadRobotKernels(Robot("igus_op"), {.folder = dir_ / "cache", .compiler = {}}); });
  EXPECT_NE(lock.find("cannot create the kernel cache's lock file"), std::string::npos) << lock;
}

// Another process's entry already in place: the built one is dropped, theirs used.
TEST_F(RobotKernelsCache, ALostRaceKeepsTheWinnersEntry) {
  const fs::path entry = dir_ / "0123456789abcdef";
  fs::create_directories(entry);
  std::ofstream(entry / kEntryLibrary) << "theirs";
  const fs::path building = BeginEntry(entry);
  WriteEntryFile(building, kEntryLibrary, "ours");
  EXPECT_FALSE(CommitEntry(building, entry));
  EXPECT_FALSE(fs::exists(building));
  std::ifstream in(entry / kEntryLibrary);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "theirs");
  const fs::path fresh = dir_ / "fedcba9876543210";
  EXPECT_TRUE(CommitEntry(BeginEntry(fresh), fresh));
  EXPECT_TRUE(fs::exists(fresh / kEntryPackage));
}

TEST(KernelCacheFolder, FromTheOptionsThenTheEnvironment) {
  const auto saved = [](const char* name) -> std::optional<std::string> {
    const char* v = std::getenv(name);
    return v != nullptr ? std::optional<std::string>(v) : std::nullopt;
  };
  const auto cache = saved("BIPEDGEN_KERNEL_CACHE"), xdg = saved("XDG_CACHE_HOME"), home = saved("HOME");
  ::setenv("BIPEDGEN_KERNEL_CACHE", "/tmp/k", 1);
  ::setenv("XDG_CACHE_HOME", "/tmp/xdg", 1);
  ::setenv("HOME", "/tmp/home", 1);
  EXPECT_EQ(KernelCacheFolder("/given"), fs::path("/given"));
  EXPECT_EQ(KernelCacheFolder({}), fs::path("/tmp/k"));
  ::unsetenv("BIPEDGEN_KERNEL_CACHE");
  EXPECT_EQ(KernelCacheFolder({}), fs::path("/tmp/xdg/bipedgen/kernels"));
  ::setenv("XDG_CACHE_HOME", "relative", 1);  // ignored, as the XDG specification asks
  EXPECT_EQ(KernelCacheFolder({}), fs::path("/tmp/home/.cache/bipedgen/kernels"));
  ::unsetenv("XDG_CACHE_HOME");
  ::unsetenv("HOME");
  EXPECT_NE(ThrownWhat([] { KernelCacheFolder({}); }).find("no folder for the kernel cache"), std::string::npos);
  for (const auto& [name, value] : {std::pair{"BIPEDGEN_KERNEL_CACHE", cache}, {"XDG_CACHE_HOME", xdg}, {"HOME", home}})
    if (value) ::setenv(name, value->c_str(), 1);
}

TEST(KernelDigest, CoversTheFilesAndTheCompiler) {
  const std::vector<derive::GeneratedFile> files = {{"a.cc", "int a;"}, {"b.h", "int b;"}};
  const std::string d = KernelDigest(files, "shim", "/usr/bin/c++");
  EXPECT_EQ(d.size(), 16u);
  EXPECT_EQ(d, KernelDigest(files, "shim", "/usr/bin/c++"));
  EXPECT_NE(d, KernelDigest({{"a.cc", "int a; "}, {"b.h", "int b;"}}, "shim", "/usr/bin/c++"));
  EXPECT_NE(d, KernelDigest({{"a.cc", "int a;"}, {"c.h", "int b;"}}, "shim", "/usr/bin/c++"));
  EXPECT_NE(d, KernelDigest(files, "shim ", "/usr/bin/c++"));
  EXPECT_NE(d, KernelDigest(files, "shim", "/usr/bin/clang++"));
}

// $BIPEDGEN_KERNEL_CXXFLAGS adds its words after bipedgen's flags (ctest sets
// -O0: compiling is what the tests check), and a digest covers them.
TEST(KernelDigest, CoversTheExtraCompileFlags) {
  const char* set = std::getenv(kKernelFlagsVariable);
  const std::optional<std::string> saved = set != nullptr ? std::optional<std::string>(set) : std::nullopt;
  const std::vector<derive::GeneratedFile> files = {{"a.cc", "int a;"}};
  ::unsetenv(kKernelFlagsVariable);
  const std::vector<std::string> plain = KernelCompileFlags();
  const std::string d = KernelDigest(files, "shim", "/usr/bin/c++");
  EXPECT_EQ(plain.back(), "-ffp-contract=off");
  ::setenv(kKernelFlagsVariable, "  -O0\t-march=x86-64 ", 1);
  std::vector<std::string> want = plain;
  want.insert(want.end(), {"-O0", "-march=x86-64"});
  EXPECT_EQ(KernelCompileFlags(), want);
  EXPECT_NE(KernelDigest(files, "shim", "/usr/bin/c++"), d);
  ::setenv(kKernelFlagsVariable, "", 1);
  EXPECT_EQ(KernelCompileFlags(), plain);
  EXPECT_EQ(KernelDigest(files, "shim", "/usr/bin/c++"), d);
  if (saved) ::setenv(kKernelFlagsVariable, saved->c_str(), 1);
  else ::unsetenv(kKernelFlagsVariable);
}

}  // namespace
}  // namespace bipedgen::app
