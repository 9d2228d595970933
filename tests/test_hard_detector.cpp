// The hard-case suite, the checker's own pieces: the NaN/Inf detector (by bit pattern), what
// 8-bit outputs make of NaN and Inf, and the analytic bound.
#include <cmath>
#include <functional>
#include <filesystem>
#include <limits>

#include "core/srgb.h"
#include "hard_cases.h"

namespace sl::test {
namespace {

// --- the NaN/Inf detector ------------------------------------------------------------------------

TEST(Detector, FindsInjectedNaNAndInfBlocksExactly) {
  ImageF img = makeImage(16, 12, glm::vec4(0.5f, 0.25f, 0.125f, 1.0f));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  for (int y = 3; y < 5; ++y)
    for (int x = 2; x < 5; ++x) img.at(x, y) = glm::vec4(nan, -nan, nan, 1.0f); // 3×2 block
  for (int y = 8; y < 10; ++y)
    for (int x = 10; x < 12; ++x) img.at(x, y) = glm::vec4(inf, -inf, 0.5f, 1.0f); // 2×2 block
  img.at(15, 11) = glm::vec4(-0.25f, 0.5f, 0.5f, 1.0f);                            // one negative
  img.at(0, 11) = glm::vec4(glm::vec3(kBackgroundSentinel), 0.0f);                 // background
  const FloatScan s = scanImage(img);
  EXPECT_EQ(s.nan, 3u * 2u * 3u);
  EXPECT_EQ(s.inf, 2u * 2u * 2u);
  EXPECT_EQ(s.negative, 1u) << "the sentinel background never counts as negative";
  EXPECT_EQ(s.covered, 16u * 12u - 1u);
  ASSERT_TRUE(s.firstNonFinite.has_value());
  EXPECT_EQ(*s.firstNonFinite, glm::uvec2(2, 3));
  // By bit pattern: a NaN made at run time (no constant the compiler could fold) is found too.
  volatile float zero = 0.0f;
  EXPECT_TRUE(isNaNBits(zero / zero));
  EXPECT_TRUE(isNonFinite(1.0f / zero));
  EXPECT_FALSE(isNonFinite(std::numeric_limits<float>::max()));
  EXPECT_FALSE(isNonFinite(std::numeric_limits<float>::denorm_min()));
}

// --- each rule of the checker alone -------------------------------------------------------------

// A 32×32 image whose centre 16×16 is covered with a value within the bound, the same as its
// reference; each case breaks exactly one rule, and only that rule's line may appear.
struct RuleCase {
  std::string name;
  std::function<void(ImageF &gpu, ImageF &ref)> breakIt;
  std::string expected; // the one failure line's start
};

TEST(CheckerRules, EachRuleFailsAloneOnAnInputThatBreaksOnlyIt) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const glm::vec3 bound(1.0f);
  const std::vector<RuleCase> cases = {
      // One pixel: within the reference rule's mismatch allowance (1% below).
      {"nan", [&](ImageF &g, ImageF &) { g.at(16, 16).g = nan; }, "1 NaN and 0 Inf channels"},
      {"inf", [&](ImageF &g, ImageF &) { g.at(16, 16).b = inf; }, "0 NaN and 1 Inf channels"},
      {"negative", [&](ImageF &g, ImageF &) { g.at(16, 16).r = -0.25f; }, "1 negative channels"},
      // Reference and render agree above the bound: only the bound can object.
      {"bound",
       [&](ImageF &g, ImageF &r) {
         for (int x = 8; x < 24; ++x) g.at(x, 8).r = r.at(x, 8).r = 1.5f;
       },
       "16 pixels above the bound"},
      // A row of 16 pixels off by 0.25, within the bound: only the reference rule.
      {"reference",
       [&](ImageF &g, ImageF &) {
         for (int x = 8; x < 24; ++x) g.at(x, 12).r += 0.25f;
       },
       "pixels above tolerance"},
  };
  Scene scene; // checkImage reads only the options' masks from it here (no lights to mask)
  CheckOptions options;
  options.allowedMismatchFraction = 0.01; // one pixel of the ~200 compared away from the edges
  for (const RuleCase &c : cases) {
    ImageF gpu = makeImage(32, 32, glm::vec4(glm::vec3(kBackgroundSentinel), 0.0f));
    for (int y = 8; y < 24; ++y)
      for (int x = 8; x < 24; ++x) gpu.at(x, y) = glm::vec4(0.5f, 0.25f, 0.125f, 1.0f);
    ImageF ref = gpu;
    const MethodCheck clean = checkImage(scene, ShadingMethod::Phong, gpu, &ref, bound, options);
    EXPECT_TRUE(clean.passed()) << c.name << ": the unbroken image fails: "
                                << (clean.failures.empty() ? "" : clean.failures[0]);
    c.breakIt(gpu, ref);
    const MethodCheck m = checkImage(scene, ShadingMethod::Phong, gpu, &ref, bound, options);
    ASSERT_EQ(m.failures.size(), 1u) << c.name << ": " << ::testing::PrintToString(m.failures);
    EXPECT_NE(m.failures[0].find(c.expected), std::string::npos) << c.name << ": " << m.failures[0];
  }
}

// What 8-bit output makes of them: NaN and −Inf become 0, +Inf becomes 255 (the encoding clamps,
// NaN → 0 explicitly): the defects are hidden, which is why the checker reads floats.
TEST(Detector, EightBitOutputHidesNaNAndInf) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  auto byte = [](float linear) { return std::lround(linearToSrgb(linear) * 255.0f); };
  EXPECT_EQ(byte(nan), 0);
  EXPECT_EQ(byte(-nan), 0);
  EXPECT_EQ(byte(inf), 255);
  EXPECT_EQ(byte(-inf), 0);
  ImageF img = makeImage(8, 8, glm::vec4(0.5f, 0.5f, 0.5f, 1.0f));
  img.at(1, 1) = glm::vec4(nan, nan, nan, 1.0f);
  img.at(6, 6) = glm::vec4(inf, -inf, nan, 1.0f);
  const std::filesystem::path png = testOutputDir() / "detector_hidden.png";
  ASSERT_TRUE(writeImage(png, img).ok());
  Result<ImageF> back = readImage(png);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(scanImage(*back).nan + scanImage(*back).inf, 0u) << "8-bit keeps no NaN or Inf";
  EXPECT_EQ(glm::vec3(back->at(1, 1)), glm::vec3(0.0f));
  EXPECT_EQ(glm::vec3(back->at(6, 6)), glm::vec3(1.0f, 0.0f, 0.0f));
  EXPECT_NEAR(back->at(0, 0).r, 0.5f, 3e-3f);
}

// The same on the GPU: a UNORM target stores NaN as 0 (Vulkan's float → UNORM conversion), so
// the naive pow's NaN pixels are indistinguishable from black ones.
TEST_F(GpuTest, EightBitTargetHidesTheNaNsAFloatTargetShows) {
  Scene s = withSentinelBackground(loadHardScene("negative_pow_base.json"));
  const FrameOptions naive{.shading = ShadingMethod::Phong, .naive = gpu::kNaiveUnguardedPow};
  const ImageF f = render(s, naive);
  s.output.background = glm::vec3(0.0f);
  const ImageF u = render(s, naive, ColorFormat::Unorm8);
  std::size_t nanPixels = 0;
  for (std::size_t i = 0; i < f.pixels.size(); ++i) {
    if (!isNaNBits(f.pixels[i].r)) continue;
    ++nanPixels;
    EXPECT_EQ(u.pixels[i].r, 0.0f) << "pixel " << i;
  }
  EXPECT_GT(nanPixels, 100u);
  EXPECT_EQ(scanImage(u).nan + scanImage(u).inf, 0u);
}

// --- the analytic bound --------------------------------------------------------------------------

TEST(AnalyticBound, UsesTheShaderClampsAndTheDistanceToTheObjects) {
  Scene s;
  Material m;
  m.ambient = glm::vec3(0.5f);
  m.diffuse = glm::vec3(1.0f);
  m.specular = glm::vec3(0.0f);
  s.materials = {m};
  Object plane;
  plane.mesh.type = MeshType::Plane; // y = 0, x and z in [−1, 1]
  s.objects = {plane};
  Light point;
  point.type = LightType::Point;
  point.diffuse = glm::vec3(1.0f);
  point.ambient = glm::vec3(0.2f);
  point.attenuation = {0.0f, 0.0f, 1.0f};
  point.position = {0.0f, 1e-6f, 0.0f}; // closer than the clamp: f_max = 1/max(1e-8, 1e-8)
  s.lights = {point};
  EXPECT_NEAR(analyticBound(s).r, 0.5 * 0.2 + 1e8, 1e8 * 2e-4);
  s.lights[0].position = {0.0f, 2.0f, 0.0f}; // 2 above the plane: f_max = 1/4
  EXPECT_NEAR(analyticBound(s).r, 0.1 + 0.25, 1e-4);
  s.lights[0].position = {4.0f, 0.0f, 0.0f}; // 3 beside its edge: f_max = 1/9
  EXPECT_NEAR(analyticBound(s).r, 0.1 + 1.0 / 9.0, 1e-4);
  s.lights[0].type = LightType::Directional; // f = 1
  EXPECT_NEAR(analyticBound(s).r, 0.1 + 1.0, 1e-3);
  s.lights[0].type = LightType::Point; // 1e31 × f_max 1e8 overflows a float: reported as Inf
  s.lights[0].position = {0.0f, 0.0f, 0.0f};
  s.lights[0].diffuse = glm::vec3(1e31f);
  EXPECT_TRUE(std::isinf(analyticBound(s).r));
}

// The sky is drawn behind the objects and mixed in by reflection and refraction: a scene lit by
// an ambient light alone, whose sky is brighter than any lit surface, must bound the sky's
// brightest colour (mix(c, sky, k) ≤ max(c, sky)), and no more than that and the lights.
TEST(AnalyticBound, IncludesTheBrightestSkyColour) {
  Scene s;
  Material m;
  m.ambient = glm::vec3(0.7f, 0.5f, 0.4f);
  s.materials = {m};
  s.objects = {Object{}};
  Light ambient;
  ambient.type = LightType::Ambient;
  ambient.ambient = glm::vec3(0.2f);
  s.lights = {ambient};
  const glm::vec3 lit(0.14f, 0.1f, 0.08f); // ka·Ia
  EXPECT_NEAR(analyticBound(s).r, lit.r, 1e-4);
  s.environment.enabled = true;
  s.environment.zenith = {0.2f, 0.4f, 0.95f};
  s.environment.horizon = {0.9f, 0.3f, 0.05f};
  s.environment.ground = {0.1f, 0.8f, 0.0f};
  const glm::vec3 b = analyticBound(s);
  EXPECT_NEAR(b.r, 0.9f, 1e-4);  // the horizon
  EXPECT_NEAR(b.g, 0.8f, 1e-4);  // the ground
  EXPECT_NEAR(b.b, 0.95f, 1e-4); // the zenith
  s.environment.zenith = s.environment.horizon = s.environment.ground = glm::vec3(0.01f);
  EXPECT_NEAR(analyticBound(s).r, lit.r, 1e-4) << "a dim sky changes nothing";
}

} // namespace
} // namespace sl::test
