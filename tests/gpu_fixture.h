#pragma once
// Shared by the GPU tests: a context with the validation layer on (any message fails the test),
// a renderer, and helpers that render a scene into an RGBA32F target and compare it with the CPU
// reference, writing a diff image when they differ.
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "core/float_image.h"
#include "image/image_io.h"
#include "reference/raster_reference.h"
#include "render/render_frame.h"

namespace sl::test {

class GpuTest : public ::testing::Test {
protected:
  void SetUp() override {
    Result<GpuContext> c = createContext({.validation = true});
    ASSERT_TRUE(c.ok()) << c.error().message;
    context = std::move(*c);
    Result<Renderer> r = createRenderer(context);
    ASSERT_TRUE(r.ok()) << r.error().message;
    renderer = std::move(*r);
  }
  void TearDown() override {
    destroyRenderer(renderer);
    destroyContext(context); // messages about leaked objects arrive here, so count after it
    EXPECT_EQ(context.validation->total(), 0u)
        << "Vulkan validation reported messages (see stderr)";
  }

  // Renders `scene` once into a new target of the scene's output size.
  ImageF render(const Scene &scene, const FrameOptions &options = {},
                ColorFormat format = ColorFormat::Float32,
                const std::vector<Mesh> *meshes = nullptr) {
    GpuScene gpuScene = uploadScene(renderer, scene, meshes);
    OffscreenTarget target =
        createOffscreenTarget(context, {scene.output.width, scene.output.height}, format);
    renderFrame(renderer, gpuScene, scene, target, options);
    ImageF image = readbackImage(target);
    destroyOffscreenTarget(context, target);
    destroyGpuScene(renderer, gpuScene);
    return image;
  }

  GpuContext context;
  Renderer renderer;
};

inline std::filesystem::path testOutputDir() {
  const char *env = std::getenv("SHADELAB_TEST_OUTPUT_DIR");
  std::filesystem::path dir = env ? env : SHADELAB_TEST_OUTPUT_DIR;
  std::filesystem::create_directories(dir);
  return dir;
}

struct Comparison {
  std::size_t compared = 0;     // pixels covered in both, away from coverage edges
  std::size_t coverageDiff = 0; // covered in one image only
  std::size_t aboveTolerance = 0;
  float maxError = 0; // over compared pixels, max over channels
};

// Compares RGB where both images cover the pixel and no pixel within one pixel of it changes
// coverage in the reference (silhouettes rasterise differently by a sub-pixel amount).
inline Comparison compareImages(const ImageF &gpu, const ImageF &ref, float tolerance) {
  Comparison c;
  auto covered = [](const ImageF &img, int x, int y) { return img.at(x, y).a > 0.5f; };
  for (int y = 0; y < int(ref.height); ++y)
    for (int x = 0; x < int(ref.width); ++x) {
      const bool g = covered(gpu, x, y), r = covered(ref, x, y);
      if (g != r) ++c.coverageDiff;
      if (!g || !r) continue;
      bool edge = false;
      for (int dy = -1; dy <= 1 && !edge; ++dy)
        for (int dx = -1; dx <= 1 && !edge; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= int(ref.width) || yy >= int(ref.height)) continue;
          edge = !covered(ref, xx, yy);
        }
      if (edge) continue;
      ++c.compared;
      const glm::vec4 d = glm::abs(gpu.at(x, y) - ref.at(x, y));
      const float e = std::max({d.r, d.g, d.b});
      c.maxError = std::max(c.maxError, e);
      if (!(e <= tolerance)) ++c.aboveTolerance; // NaN counts as above
    }
  return c;
}

// Writes gpu, reference and |difference| × 10 as EXR files named after the test.
inline void writeDiffImages(const std::string &name, const ImageF &gpu, const ImageF &ref) {
  ImageF diff = makeImage(ref.width, ref.height);
  for (std::size_t i = 0; i < diff.pixels.size(); ++i)
    diff.pixels[i] = glm::vec4(glm::vec3(glm::abs(gpu.pixels[i] - ref.pixels[i])) * 10.0f, 1.0f);
  const std::filesystem::path dir = testOutputDir();
  (void)writeImage(dir / (name + "_gpu.exr"), gpu);
  (void)writeImage(dir / (name + "_ref.exr"), ref);
  (void)writeImage(dir / (name + "_diff.exr"), diff);
}

inline std::string currentTestName() {
  const auto *info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string n = std::string(info->test_suite_name()) + "_" + info->name();
  for (char &ch : n)
    if (ch == '/') ch = '_';
  return n;
}

} // namespace sl::test
