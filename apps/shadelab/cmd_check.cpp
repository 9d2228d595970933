// shadelab check SCENE...: the numerical hard-case checker (engine/check/checker.h,
// docs/robustness.md). One short line per scene per pipeline (check_report.h; --verbose adds the
// details below each), then "N passed, M failed"; or, with --json, one JSON document. Exit 0 only
// if every check passes.
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "apps/shadelab/commands.h"
#include "check/check_report.h"
#include "abi/negative_controls.h"
#include "check/checker.h"
#include "core/log.h"
#include "image/image_io.h"
#include "io/gltf_scene.h"

namespace sl::app {

namespace {

struct CheckCommandOptions {
  std::vector<std::string> scenes;
  std::string shading;
  std::optional<float> tolerance;
  std::uint32_t naive = 0;
  std::string diffDir;
  std::string assetRoot;
  std::vector<std::string> overrides; // -D
  bool json = false;
  DeviceOptions device;
};

// gpu, reference and |difference| × 10 as EXR files: NAME_METHOD_{gpu,ref,diff}.exr.
void writeDiffImages(const std::filesystem::path &dir, const std::string &name,
                     const MethodCheck &m) {
  ImageF diff = makeImage(m.gpu.width, m.gpu.height);
  for (std::size_t i = 0; i < diff.pixels.size() && i < m.reference.pixels.size(); ++i)
    diff.pixels[i] =
        glm::vec4(glm::vec3(glm::abs(m.gpu.pixels[i] - m.reference.pixels[i])) * 10.0f, 1.0f);
  const std::string stem = fmt::format("{}_{}", name, toString(m.method));
  (void)writeImage(dir / (stem + "_gpu.exr"), m.gpu);
  if (m.compared) {
    (void)writeImage(dir / (stem + "_ref.exr"), m.reference);
    (void)writeImage(dir / (stem + "_diff.exr"), diff);
  }
}

// The lines printed (or, with --json, the scenes' objects) so far.
struct CheckTally {
  std::size_t passed = 0, failed = 0; // pipelines
  nlohmann::ordered_json scenes = nlohmann::ordered_json::array();
};

// Checks one scene and prints a line per pipeline (with --json: adds the scene's object).
void checkOne(GpuSession &s, const CheckCommandOptions &o, const std::string &path,
              const Scene &scene, std::optional<ShadingMethod> only, CheckTally &tally) {
  const HardCase *hardCase = findHardCase(path);
  CheckOptions options = checkOptionsFor(hardCase, scene, only, o.tolerance);
  options.naive = o.naive;
  options.keepImages = !o.diffDir.empty();
  const CheckResult result = checkScene(s, scene, options);
  const bool details = log::level() <= log::Level::Info; // -v, --verbose
  for (const MethodCheck &m : result.methods) {
    ++(m.passed() ? tally.passed : tally.failed);
    const std::string known = knownIssue(hardCase, m);
    if (!o.json) {
      std::printf("%s %s%s\n", path.c_str(), describe(m, options).c_str(),
                  known.empty() ? "" : fmt::format(" (known issue: {})", known).c_str());
      if (details) std::printf("  %s\n", describeDetails(m, options).c_str());
    }
    if (!m.passed() && !o.diffDir.empty())
      writeDiffImages(o.diffDir, std::filesystem::path(path).stem().string(), m);
  }
  if (o.json) tally.scenes.push_back(sceneCheckJson(path, result, options, hardCase));
  std::fflush(stdout);
}

int runCheck(const CheckCommandOptions &o) {
  Result<std::optional<ShadingMethod>> only = parseShadingOption(o.shading);
  if (!only) return fail(only.error().message);
  if (!o.diffDir.empty() && !std::filesystem::is_directory(o.diffDir))
    return fail(fmt::format("--diff-dir: folder {} does not exist", o.diffDir));
  // Load every scene first, so that a typo in the last one costs no rendering.
  std::vector<Scene> scenes;
  for (const std::string &path : o.scenes) {
    Result<Scene> scene =
        loadSceneOrModel(path, std::nullopt, loadOptions(o.assetRoot, o.overrides));
    if (!scene) return fail(scene.error().message);
    scenes.push_back(std::move(*scene));
  }

  GpuSession s;
  if (Result<void> ok = startSession(s, contextOptions(o.device)); !ok)
    return fail(ok.error().message);
  CheckTally tally;
  for (std::size_t i = 0; i < scenes.size(); ++i)
    checkOne(s, o, o.scenes[i], scenes[i], *only, tally);
  if (o.json)
    std::printf("%s\n", checkReportJson(tally.scenes).dump(2).c_str());
  else
    std::printf("%zu passed, %zu failed\n", tally.passed, tally.failed);
  return unlessValidationFailed(validationMessages(s), tally.failed == 0 ? 0 : kExitFailure);
}

void defineCheckOptions(CLI::App &cmd, CheckCommandOptions &o) {
  cmd.add_option("scenes", o.scenes,
                 "scene files or glTF models; those of tests/hard/ use their case's tolerance and "
                 "masks")
      ->required();
  addShadingOption(cmd, o.shading, "check only this pipeline: flat, gouraud or phong");
  cmd.add_option("--tolerance", o.tolerance,
                 "override the tolerance on |gpu − ref| / max(1, |ref|)")
      ->check(finiteNumber(true));
  cmd.add_option("--diff-dir", o.diffDir,
                 "write gpu, reference and difference EXR images of failing checks here");
  // Shown in --help: a hidden option has no name in CLI11's errors (": Value 99 not in range").
  cmd.add_option("--naive", o.naive,
                 "negative control: render with the naive variants BITS (gpu::kNaive*, "
                 "docs/robustness.md), which the cases that guard against them must fail")
      ->check(CLI::Range(0u, gpu::kNaiveAll));
  cmd.add_flag("--json", o.json,
               "print one JSON document instead of the lines (docs/robustness.md lists its "
               "fields)");
  addAssetRootOption(cmd, o.assetRoot);
  addOverrideOption(cmd, o.overrides);
  addDeviceOptions(cmd, o.device);
}

} // namespace

Command checkCommand(CLI::App &cmd) { return defineCommand(cmd, defineCheckOptions, runCheck); }

} // namespace sl::app
