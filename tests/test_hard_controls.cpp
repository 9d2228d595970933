// The hard-case suite, negative controls: a deliberately unguarded variant of a pipeline
// (gpu::kNaive* bits) must fail the case that guards against it, for the reason it guards.
#include <cstdio>
#include <string>
#include <vector>

#include "hard_cases.h"

namespace sl::test {
namespace {

// --- negative controls: a deliberately unguarded variant must fail -------------------------------

struct NegativeControlCase {
  std::string file;
  std::uint32_t naive;
};

class NegativeControl : public GpuTest,
                        public ::testing::WithParamInterface<NegativeControlCase> {};

TEST_P(NegativeControl, NaiveVariantFails) {
  const HardCase &c = hardCase(GetParam().file);
  CheckOptions o = c.options;
  o.naive = GetParam().naive;
  const CheckResult r = checkScene(session, loadHardScene(c.file), o);
  EXPECT_FALSE(r.passed()) << c.file << " with naive bits " << o.naive
                           << " passed: the check cannot fail" << describeAll(r, o);
  std::printf("negative control %s naive %u:%s\n", c.file.c_str(), o.naive,
              describeAll(r, o).c_str());
}

std::vector<NegativeControlCase> negativeControlCases() {
  std::vector<NegativeControlCase> cases;
  for (const HardCase &c : hardCases())
    for (std::uint32_t bit = 1; bit != 0; bit <<= 1)
      if (c.catches & bit) cases.push_back({c.file, bit});
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Cases, NegativeControl, ::testing::ValuesIn(negativeControlCases()),
                         [](const auto &info) {
                           return testName(info.param.file) + "_naive" +
                                  std::to_string(info.param.naive);
                         });

TEST_F(GpuTest, NegativeControlsFailForTheReasonTheyGuard) {
  // pow of a negative base: NaN (lavapipe: pow(x < 0, y) is NaN for a uniform y, even 2 and 32).
  {
    const HardCase &c = hardCase("negative_pow_base.json");
    CheckOptions o = c.options;
    o.naive = gpu::kNaiveUnguardedPow;
    const CheckResult r = checkScene(session, loadHardScene(c.file), o);
    for (const MethodCheck &m : r.methods)
      EXPECT_TRUE(m.scan.nan > 0 || m.aboveTolerance > 0) << describe(m, o);
  }
  // No renormalisation: the highlight on the coarse sphere is far too dim (Phong only).
  {
    const HardCase &c = hardCase("renormalisation.json");
    CheckOptions o = c.options;
    o.naive = gpu::kNaiveNoRenormalize;
    const MethodCheck m =
        methodResult(checkScene(session, loadHardScene(c.file), o), ShadingMethod::Phong);
    EXPECT_GT(m.maxError, 0.3f) << describe(m, o);
    EXPECT_GT(m.aboveTolerance, m.comparedPixels / 10) << describe(m, o);
  }
  // No distance clamp: f = 1/d² ≈ 1e12 at the pixel 1e-6 below light A: over the bound.
  {
    const HardCase &c = hardCase("light_on_surface.json");
    CheckOptions o = c.options;
    o.naive = gpu::kNaiveNoDistanceClamp;
    const MethodCheck m =
        methodResult(checkScene(session, loadHardScene(c.file), o), ShadingMethod::Phong);
    EXPECT_TRUE(m.aboveBound > 0 || m.scan.inf > 0 || m.scan.nan > 0) << describe(m, o);
    EXPECT_GT(m.maxValue, 1e10f) << describe(m, o);
  }
}

// --- negative pow base: lavapipe's choices and the uniform α = 2 ---------------------------------

// Which planes of negative_pow_base.json the naive variant turns to NaN, documented per device:
// on lavapipe every uniform α gives NaN for a negative base (HARDCASES: only a constant exponent
// 2 or 4 is rewritten to a multiply; shininess is always a push constant here).
TEST_F(GpuTest, NaivePowOfNegativeBaseIsNaNForEveryUniformAlpha) {
  Scene s = loadHardScene("negative_pow_base.json");
  CheckOptions o = hardCase("negative_pow_base.json").options;
  o.methods = {ShadingMethod::Phong};
  o.keepImages = true;
  o.naive = gpu::kNaiveUnguardedPow;
  const ImageF img = checkScene(session, s, o).methods[0].gpu;
  const ImageF ref =
      renderRasterReference(withSentinelBackground(s), {.shading = ShadingMethod::Phong});
  // Each plane fills a third of the image; the far half (top rows, z < -0.3) has r·o < 0.
  for (int plane = 0; plane < 3; ++plane) {
    std::size_t nan = 0, negativeBase = 0;
    for (std::uint32_t y = 0; y < img.height / 4; ++y)
      for (std::uint32_t x = plane * img.width / 3 + 4; x < (plane + 1) * img.width / 3 - 4; ++x) {
        if (!isCovered(ref.at(x, y))) continue;
        ++negativeBase;
        nan += isNaNBits(img.at(x, y).r);
      }
    const bool lavapipe = context.chosen.name.find("llvmpipe") != std::string::npos;
    std::printf("plane %s: %zu of %zu pixels with r·o < 0 are NaN under the naive pow (%s)\n",
                s.objects[plane].name.c_str(), nan, negativeBase, context.chosen.name.c_str());
    ASSERT_GT(negativeBase, 50u);
    if (lavapipe) {
      EXPECT_EQ(nan, negativeBase) << s.objects[plane].name;
    }
  }
  // The guarded pipelines give the reference's ambient + diffuse there (no specular; α = 2.0 as a
  // uniform agrees with the CPU's pow(x, 2.0f) everywhere: the case's reference comparison).
  o.naive = 0;
  const ImageF guarded = checkScene(session, s, o).methods[0].gpu;
  for (std::uint32_t y = 0; y < img.height / 4; ++y)
    for (std::uint32_t x = 0; x < img.width; ++x)
      if (isCovered(ref.at(x, y))) {
        ASSERT_NEAR(guarded.at(x, y).r, ref.at(x, y).r, 1e-6f) << x << "," << y;
      }
}

} // namespace
} // namespace sl::test
