// Every command agrees with every other on every shipped scene (issue 16): for each scene file
// under data/scenes/ (found recursively when the tests run, so a new scene is covered without
// editing this file) and each of flat, Gouraud and Phong,
//   - `render --shading M`, `batch` frame 0 and the viewer's `--script` screenshot after key
//     1/2/3 are the same pixels, bit for bit (8-bit files; batch and view also as EXR floats);
//   - `check` passes that method;
//   - where the exact reference can draw the scene (exactReferenceSupports), `reference` agrees
//     with the GPU float image within kExactAgreement (below) on pixels covered in both.
// The images are small (kWidth wide, the scene's aspect) so that the whole suite adds minutes to
// CI; `check` runs at the scene's own size, as a user runs it. One gtest case per scene, one
// failure message per method. Everything runs through the built executable with validation on.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "image/image_io.h"
#include "image/metrics.h"
#include "io/scene_loader.h"
#include "reference/exact_reference.h"

#include "run_command.h"
#include "xvfb_environment.h"

namespace sl {
namespace {

namespace fs = std::filesystem;

const auto *const kXvfb = ::testing::AddGlobalTestEnvironment(new test::XvfbEnvironment);

constexpr std::uint32_t kWidth = 96; // the height keeps the scene's aspect

// `reference` against the GPU's float image, RMSE over the pixels covered in both. The exact
// reference has no tessellation, so this bounds the mesh's error as much as the pipelines':
// docs/benchmarks.md measures RMSE 0.047–0.052 for the three methods on the coarsest spheres of
// its table (8×4, default scene), and no shipped scene is coarser. The test prints the measured
// values; docs/robustness.md ("Every command on every shipped scene") lists them (largest passing:
// 0.042, flat on default.json).
constexpr double kExactAgreement = 0.05;

const char *const kMethods[] = {"flat", "gouraud", "phong"};

std::vector<std::string> shippedScenes() {
  const fs::path root = fs::path(SHADELAB_SOURCE_DIR) / "data/scenes";
  std::vector<std::string> scenes;
  for (const fs::directory_entry &e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file() && e.path().extension() == ".json")
      scenes.push_back(e.path().lexically_relative(root).generic_string());
  std::sort(scenes.begin(), scenes.end());
  return scenes;
}

std::string caseName(const ::testing::TestParamInfo<std::string> &info) {
  std::string name = info.param.substr(0, info.param.size() - 5); // without .json
  for (char &c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

// Pixels that differ in any channel, or -1 when an image is missing or the sizes differ.
long differingPixels(const fs::path &a, const fs::path &b) {
  Result<ImageF> x = readImage(a, true), y = readImage(b, true);
  if (!x.ok() || !y.ok() || x->width != y->width || x->height != y->height) return -1;
  long n = 0;
  for (std::size_t i = 0; i < x->pixels.size(); ++i) n += x->pixels[i] != y->pixels[i];
  return n;
}

class Consistency : public ::testing::TestWithParam<std::string> {
protected:
  void SetUp() override {
    scene = (fs::path(SHADELAB_SOURCE_DIR) / "data/scenes" / GetParam()).string();
    dir = fs::path(SHADELAB_TEST_OUTPUT_DIR) / "consistency" / caseName({GetParam(), 0});
    fs::remove_all(dir);
    fs::create_directories(dir);
    Result<Scene> loaded = loadSceneFile(scene);
    ASSERT_TRUE(loaded.ok()) << loaded.error().message;
    loadedScene = *loaded;
    const Output &o = loadedScene.output;
    height = std::max(1u, std::uint32_t(std::lround(double(kWidth) * o.height / o.width)));
    size = fmt::format("{}x{}", kWidth, height);
  }
  fs::path out(const std::string &name) const { return dir / name; }
  // `shadelab ARGS`; a failure names the command.
  void run(const std::string &args) {
    const test::CommandResult r = test::runShadelab(args);
    EXPECT_EQ(r.status, 0) << "shadelab " << args << "\n" << r.output;
  }
  void renderEachMethod() {
    for (const char *m : kMethods)
      run(fmt::format("render {} --size {} --shading {} -o {}", scene, size, m,
                      out(std::string("render_") + m + ".png").string()));
  }
  void batchEachMethod() {
    const fs::path jobs = out("jobs.json");
    std::ofstream(jobs) << fmt::format(
        R"({{"jobs": [
  {{"scene": "{0}", "output": "batch_{{shading}}.png", "shading": ["flat", "gouraud", "phong"],
    "size": [{1}, {2}]}},
  {{"scene": "{0}", "output": "batch_{{shading}}.exr", "shading": ["flat", "gouraud", "phong"],
    "size": [{1}, {2}]}}]}})",
        scene, kWidth, height);
    run(fmt::format("batch {} --out {} --progress none --summary {}", jobs.string(), dir.string(),
                    out("summary.json").string()));
  }
  // One viewer session: keys 1, 2, 3, each followed by an 8-bit and a float screenshot.
  void viewEachMethod() {
    std::string script;
    for (int k = 0; k < 3; ++k)
      script += fmt::format("key {}\nscreenshot {}\nscreenshot {}\n", k + 1,
                            out(std::string("view_") + kMethods[k] + ".png").string(),
                            out(std::string("view_") + kMethods[k] + ".exr").string());
    std::ofstream(out("script.txt")) << script;
    run(fmt::format("view {} --size {} --no-vsync --no-hot-reload --script {}", scene, size,
                    out("script.txt").string()));
  }
  std::string scene;
  Scene loadedScene;
  fs::path dir;
  std::uint32_t height = 0;
  std::string size;
};

TEST_P(Consistency, RenderBatchViewCheckAndReferenceAgree) {
  renderEachMethod();
  batchEachMethod();
  viewEachMethod();
  for (const char *m : kMethods) {
    const std::string method(m);
    const fs::path render = out("render_" + method + ".png");
    EXPECT_EQ(differingPixels(render, out("batch_" + method + ".png")), 0)
        << method << ": batch frame 0 is not render's image (-1: missing or another size)";
    EXPECT_EQ(differingPixels(render, out("view_" + method + ".png")), 0)
        << method << ": the viewer's screenshot is not render's image";
    EXPECT_EQ(differingPixels(out("batch_" + method + ".exr"), out("view_" + method + ".exr")), 0)
        << method << ": the viewer's float screenshot is not batch's EXR";
  }

  // check: one line per method, "SCENE METHOD PASS|FAIL ...".
  const test::CommandResult check = test::runShadelab("check " + scene);
  for (const char *m : kMethods) {
    const std::string head = fmt::format("{} {:<7} ", scene, m);
    const std::size_t at = check.output.find(head);
    ASSERT_NE(at, std::string::npos) << "check printed no line for " << m << "\n" << check.output;
    const std::string line = check.output.substr(at, check.output.find('\n', at) - at);
    EXPECT_EQ(line.compare(head.size(), 4, "PASS"), 0) << "check fails " << m << ": " << line;
  }

  if (Result<void> supported = exactReferenceSupports(loadedScene); !supported) {
    std::printf("reference: not compared (%s)\n", supported.error().message.c_str());
    return;
  }
  const fs::path reference = out("reference.exr");
  run(fmt::format("reference {} --size {} -o {}", scene, size, reference.string()));
  Result<ImageF> exact = readImage(reference);
  ASSERT_TRUE(exact.ok()) << exact.error().message;
  for (const char *m : kMethods) {
    Result<ImageF> gpu = readImage(out(std::string("batch_") + m + ".exr"));
    ASSERT_TRUE(gpu.ok()) << gpu.error().message;
    Result<ImageMetrics> e = compareImages(*gpu, *exact, CompareMask::BothCovered);
    ASSERT_TRUE(e.ok()) << e.error().message;
    std::printf("reference vs %-7s: rmse %.4g, max %.3g over %zu pixels, %zu coverage mismatches\n",
                m, e->rmse, e->maxAbs, e->compared, e->coverageMismatch);
    EXPECT_EQ(e->nonFinite, 0u) << m;
    EXPECT_LE(e->rmse, kExactAgreement) << m << ": the GPU image is far from the exact reference";
  }
}

INSTANTIATE_TEST_SUITE_P(ShippedScenes, Consistency, ::testing::ValuesIn(shippedScenes()),
                         caseName);

} // namespace
} // namespace sl
