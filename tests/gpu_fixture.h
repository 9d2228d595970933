#pragma once
// Shared by the GPU tests: a session (render/gpu_session.h) with the validation layer on (any
// message fails the test), and helpers that render a scene into an RGBA32F target and compare it
// with the CPU reference, writing a diff image when they differ.
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "core/float_image.h"
#include "image/image_io.h"
#include "image/metrics.h"
#include "reference/raster_reference.h"
#include "render/gpu_session.h"
#include "render/render_frame.h"

namespace sl::test {

class GpuTest : public ::testing::Test {
protected:
  void SetUp() override {
    Result<void> started = startSession(session, {.validation = true});
    ASSERT_TRUE(started.ok()) << started.error().message;
  }
  void TearDown() override {
    endSession(session); // messages about leaked objects arrive here, so count after it
    EXPECT_EQ(validationMessages(session), 0u)
        << "Vulkan validation reported messages (see stderr)";
  }

  // Renders `scene` once into the session's target, made the scene's output size.
  ImageF render(const Scene &scene, const FrameOptions &options = {},
                ColorFormat format = ColorFormat::Float32,
                const std::vector<Mesh> *meshes = nullptr) {
    useScene(session, scene, meshes);
    useTarget(session, {scene.output.width, scene.output.height}, format);
    renderFrame(renderer, session.scene, scene, session.target, options);
    return readbackImage(session.target);
  }

  GpuSession session;
  GpuContext &context = session.context;
  Renderer &renderer = session.renderer;
};

inline std::filesystem::path testOutputDir() {
  const char *env = std::getenv("SHADELAB_TEST_OUTPUT_DIR");
  std::filesystem::path dir = env ? env : SHADELAB_TEST_OUTPUT_DIR;
  std::filesystem::create_directories(dir);
  return dir;
}

// Compares RGB (image/metrics.h) where both images cover the pixel and no pixel within one pixel
// of it changes coverage in the reference (silhouettes rasterise differently by a sub-pixel
// amount); aboveTolerance counts the compared pixels above `tolerance`, NaN and Inf included.
inline ImageMetrics compareWithReference(const ImageF &gpu, const ImageF &ref, float tolerance) {
  Result<ImageMetrics> m = compareImages(
      gpu, ref,
      {.mask = CompareMask::BothCovered, .edges = EdgeMargin::AroundB, .tolerance = tolerance});
  EXPECT_TRUE(m.ok()) << m.error().message;
  return m.ok() ? *m : ImageMetrics{};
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
