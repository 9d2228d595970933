// shadelab check SCENE...: the numerical hard-case checker (engine/check/checker.h,
// docs/robustness.md). One line per scene per pipeline; exit 0 only if every check passes.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "apps/shadelab/commands.h"
#include "check/checker.h"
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
  DeviceOptions device;
};

// Everything the check owns on the GPU, torn down in one place in reverse order.
struct CheckSession {
  GpuContext context;
  Renderer renderer;
  ~CheckSession() {
    if (renderer.context) destroyRenderer(renderer);
    destroyContext(context);
  }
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

int runCheck(const CheckCommandOptions &o) {
  std::optional<ShadingMethod> only;
  if (!o.shading.empty()) {
    only = parseShadingMethod(o.shading);
    if (!only)
      return fail(fmt::format("--shading: unknown method '{}' (flat, gouraud, phong)", o.shading));
  }
  if (!o.diffDir.empty() && !std::filesystem::is_directory(o.diffDir))
    return fail(fmt::format("--diff-dir: folder {} does not exist", o.diffDir));
  // Load every scene first, so that a typo in the last one costs no rendering.
  std::vector<Scene> scenes;
  for (const std::string &path : o.scenes) {
    Result<Scene> scene = loadSceneOrModel(path);
    if (!scene) return fail(scene.error().message);
    scenes.push_back(std::move(*scene));
  }

  CheckSession s;
  Result<GpuContext> context =
      createContext({.validation = o.device.validation, .device = o.device.device});
  if (!context) return fail(context.error().message);
  s.context = std::move(*context);
  Result<Renderer> renderer = createRenderer(s.context);
  if (!renderer) return fail(renderer.error().message);
  s.renderer = std::move(*renderer);

  bool allPassed = true;
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    const HardCase *hardCase = findHardCase(o.scenes[i]);
    CheckOptions options = hardCase ? hardCase->options : defaultCheckOptions(scenes[i]);
    if (only) options.methods = {*only};
    if (o.tolerance) options.tolerance = *o.tolerance;
    options.naive = o.naive;
    options.keepImages = !o.diffDir.empty();
    const CheckResult result = checkScene(s.renderer, scenes[i], options);
    for (const MethodCheck &m : result.methods) {
      const bool known = hardCase && !m.passed() && hardCase->knownToFail(m.method);
      std::printf("%s %s%s\n", o.scenes[i].c_str(), describe(m, options).c_str(),
                  known ? fmt::format(" (known issue: {})", hardCase->knownIssue).c_str() : "");
      if (!m.passed() && !o.diffDir.empty())
        writeDiffImages(o.diffDir, std::filesystem::path(o.scenes[i]).stem().string(), m);
    }
    std::fflush(stdout);
    allPassed = allPassed && result.passed();
  }
  if (s.context.validation->total() > 0)
    return fail(
        fmt::format("{} Vulkan validation messages (see above)", s.context.validation->total()));
  return allPassed ? 0 : 1;
}

} // namespace

Command addCheckCommand(CLI::App &app) {
  auto o = std::make_shared<CheckCommandOptions>();
  CLI::App *cmd = app.add_subcommand(
      "check", "render scenes with each pipeline into float and check them: no NaN/Inf, no "
               "negatives, the analytic bound, and the CPU reference (docs/robustness.md)");
  cmd->add_option("scenes", o->scenes,
                  "scene files or glTF models; those of tests/hard/ use their case's tolerance and "
                  "masks")
      ->required();
  cmd->add_option("--shading", o->shading, "check only this pipeline: flat, gouraud or phong");
  cmd->add_option("--tolerance", o->tolerance,
                  "override the tolerance on |gpu − ref| / max(1, |ref|)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--diff-dir", o->diffDir,
                  "write gpu, reference and difference EXR images of failing checks here");
  // Negative controls (gpu::kNaive* bits): for demonstrating that the checks can fail.
  cmd->add_option("--naive", o->naive)->group("")->check(CLI::Range(0u, 15u));
  addDeviceOptions(*cmd, o->device);
  return [o] { return runCheck(*o); };
}

} // namespace sl::app
