// The numerical hard-case suite (docs/robustness.md, ../shared/HARDCASES.md), part 1: every scene
// of tests/hard/ through the checker (engine/check/checker.h) with the guarded pipelines, the
// case table itself and the `shadelab check` command. The other parts: test_hard_controls.cpp
// (negative controls), test_hard_analytic.cpp (cases that need more than a file),
// test_hard_detector.cpp (the NaN/Inf detector and the bound), test_hard_load_errors.cpp and
// test_hard_random_scenes.cpp. GPU tests run on the default device (lavapipe in CI) with the
// validation layer on; any message fails the test.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "hard_cases.h"
#include "run_command.h"

namespace sl::test {
namespace {

// --- every case passes with the guarded pipelines ------------------------------------------------

class HardCaseFile : public GpuTest, public ::testing::WithParamInterface<std::string> {};

TEST_P(HardCaseFile, PassesWithGuardedPipelines) {
  const HardCase &c = hardCase(GetParam());
  CheckOptions o = c.options;
  o.keepImages = true;
  const CheckResult r = checkScene(session, loadHardScene(c.file), o);
  ASSERT_EQ(r.methods.size(), o.methods.size());
  // No case lists known failures any more (the last, Gouraud's undershoot, is fixed): every
  // pipeline must pass, and a new known failure would have to be handled here first.
  EXPECT_TRUE(c.knownFailures.empty()) << c.file;
  for (const MethodCheck &m : r.methods) {
    EXPECT_GT(m.scan.covered, 0u) << toString(m.method);
    EXPECT_TRUE(m.passed()) << c.file << " (" << c.probes << "):\n  " << describe(m, o);
  }
  if (!r.passed()) writeFailureImages(currentTestName(), r);
}

// What gouraud.frag's clamp (clampInterpolatedColor) guards against, and nothing else: without
// it the case fails by negative values only; with it, it passes.
TEST_F(GpuTest, GouraudSteepInterpolationFailsOnlyByNegativesWithoutTheClamp) {
  const HardCase &c = hardCase("gouraud_steep_interpolation.json");
  CheckOptions o = c.options;
  o.methods = {ShadingMethod::Gouraud};
  o.naive = gpu::kNaiveNoInterpolantClamp;
  const Scene scene = loadHardScene(c.file);
  const MethodCheck naive = methodResult(checkScene(session, scene, o), ShadingMethod::Gouraud);
  EXPECT_EQ(naive.scan.nan + naive.scan.inf + naive.aboveBound + naive.aboveTolerance, 0u)
      << describe(naive, o);
  EXPECT_EQ(naive.failures.size(), 1u) << describe(naive, o);
  EXPECT_GT(naive.scan.negative, 0u) << describe(naive, o);
  // The error is small against the triangle's range (1.5e9) but flips the sign.
  EXPECT_GT(naive.scan.mostNegative, -1e6f) << describe(naive, o);
  o.naive = 0;
  const MethodCheck guarded = methodResult(checkScene(session, scene, o), ShadingMethod::Gouraud);
  EXPECT_TRUE(guarded.passed()) << describe(guarded, o);
  EXPECT_EQ(guarded.scan.negative, 0u) << describe(guarded, o);
}

std::vector<std::string> hardCaseFiles() {
  std::vector<std::string> files;
  for (const HardCase &c : hardCases()) files.push_back(c.file);
  return files;
}

std::string testName(std::string s) {
  for (char &ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
}

INSTANTIATE_TEST_SUITE_P(Cases, HardCaseFile, ::testing::ValuesIn(hardCaseFiles()),
                         [](const auto &info) { return testName(info.param); });

TEST(HardCaseTable, EveryFileHasSettingsAndEverySettingAFile) {
  std::size_t files = 0;
  for (const auto &entry : std::filesystem::directory_iterator(hardScenePath(""))) {
    if (entry.path().extension() != ".json") continue;
    ++files;
    EXPECT_NE(findHardCase(entry.path().filename().string()), nullptr) << entry.path();
  }
  EXPECT_EQ(files, hardCases().size());
  for (const HardCase &c : hardCases()) {
    EXPECT_TRUE(std::filesystem::exists(hardScenePath(c.file))) << c.file;
    std::ifstream in(hardScenePath(c.file));
    std::string first;
    std::getline(in, first);
    EXPECT_EQ(first.rfind("// ", 0), 0u) << c.file << ": must start with a // comment";
  }
}

// --- the command ---------------------------------------------------------------------------------

using CliRun = test::CommandResult;

CliRun shadelab(const std::string &args) { return test::runShadelab(args); }

std::size_t countOf(const std::string &s, const std::string &what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

TEST(CheckCommand, OneLinePerScenePerPipelineAndTheExitStatus) {
  const std::string a = hardScenePath("light_behind.json"),
                    b = hardScenePath("renormalisation.json");
  const CliRun ok = shadelab("check " + a + " " + b);
  EXPECT_EQ(ok.status, 0) << ok.output;
  EXPECT_EQ(countOf(ok.output, " PASS "), 6u) << ok.output;
  EXPECT_EQ(countOf(ok.output, "\n"), 7u) << ok.output; // and the summary

  const CliRun one = shadelab("check --shading phong --tolerance 0.01 " + b);
  EXPECT_EQ(one.status, 0) << one.output;
  EXPECT_EQ(countOf(one.output, "phong   PASS"), 1u) << one.output;
  EXPECT_NE(one.output.find("above 0.01"), std::string::npos) << one.output;

  const CliRun naive = shadelab("check --naive 2 --shading phong " + b);
  EXPECT_EQ(naive.status, 1) << naive.output;
  EXPECT_EQ(countOf(naive.output, " FAIL "), 1u) << naive.output;
  EXPECT_NE(naive.output.find(" -- "), std::string::npos) << naive.output;

  const CliRun missing = shadelab("check " + hardScenePath("no_such_case.json"));
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.output.find("no_such_case.json: cannot open"), std::string::npos)
      << missing.output;
}

} // namespace
// Scenes that are not hard cases get the texture tolerance exactly when they sample textures.
TEST(CheckOptions, TexturedScenesGetTheTextureTolerance) {
  Scene s;
  s.materials.push_back(Material{});
  s.objects.push_back(Object{});
  EXPECT_EQ(defaultCheckOptions(s).tolerance, CheckOptions{}.tolerance);
  s.materials[0].texture = TextureRef{};
  EXPECT_EQ(defaultCheckOptions(s).tolerance, kTextureTolerance);
  EXPECT_EQ(defaultCheckOptions(s).allowedMismatchFraction, kTextureMismatchFraction);
}

} // namespace sl::test
