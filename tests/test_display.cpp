// The display curves of shaders/include/shadelab/display.h (compiled for the CPU by
// engine/shading/display.h, the code the fragment shaders run) against values computed here from
// the published formulas, in double, written the way each source writes them, not the way the
// header does. Float against double: agreement to ~1e-7 measured; tolerance 1e-6.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "shading/display.h"

namespace sl {
namespace {

constexpr double kTolerance = 1e-6;

glm::vec3 grey(float v) { return glm::vec3(v); }

// Reinhard et al. 2002, "Photographic Tone Reproduction for Digital Images", eq. 3:
// L_d = L / (1 + L), here per channel.
double reinhard(double l) { return l / (1.0 + l); }

// Narkowicz 2016, "ACES Filmic Tone Mapping Curve": (x(ax + b)) / (x(cx + d) + e), a = 2.51,
// b = 0.03, c = 2.43, d = 0.59, e = 0.14, saturated.
double aces(double x) {
  const double y = (x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14);
  return std::clamp(y, 0.0, 1.0);
}

// Khronos PBR Neutral, the specification's formulas (KhronosGroup/ToneMapping,
// PBR_Neutral/README.md "PBR Neutral Specification"): F90 = 0.04, Ks = 0.8 − F90, Kd = 0.15;
// f = x − x²/(4 F90) for x ≤ 2 F90, else F90, x = min(R, G, B); p = max(c − f);
// p_n = 1 − (1 − Ks)²/(p + 1 − 2 Ks); g = 1/(Kd (p − p_n) + 1);
// c_out = c − f for p ≤ Ks, else (c − f)(p_n/p) g + p_n (1 − g).
glm::dvec3 neutral(glm::dvec3 c) {
  const double f90 = 0.04, ks = 0.8 - f90, kd = 0.15;
  const double x = std::min({c.x, c.y, c.z});
  const double f = x <= 2 * f90 ? x - x * x / (4 * f90) : f90;
  const glm::dvec3 cf = c - f;
  const double p = std::max({cf.x, cf.y, cf.z});
  if (p <= ks) return cf;
  const double pn = 1 - (1 - ks) * (1 - ks) / (p + 1 - 2 * ks);
  const double g = 1 / (kd * (p - pn) + 1);
  return cf * (pn / p) * g + glm::dvec3(pn * (1 - g));
}

glm::vec3 curve(std::uint32_t k, glm::vec3 c) {
  return display::displayTransform(c, glm::vec3(1.0f), k);
}

void expectNear(glm::vec3 actual, glm::dvec3 expected, const char *what) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(actual[i], expected[i], kTolerance) << what << " " << i;
}

TEST(Display, ReinhardAtZeroOneLargeAndPublishedPoints) {
  EXPECT_EQ(curve(gpu::kDisplayReinhard, grey(0.0f)).x, 0.0f);
  EXPECT_NEAR(curve(gpu::kDisplayReinhard, grey(1.0f)).x, 0.5, kTolerance); // L/(1+L) at 1
  EXPECT_NEAR(curve(gpu::kDisplayReinhard, grey(3.0f)).x, 0.75, kTolerance);
  EXPECT_NEAR(curve(gpu::kDisplayReinhard, grey(1e6f)).x, reinhard(1e6), kTolerance); // 1 − 1e-6
  EXPECT_LT(curve(gpu::kDisplayReinhard, grey(1e6f)).x, 1.0f) << "never reaches 1";
  const glm::vec3 c(0.18f, 2.0f, 40.0f);
  expectNear(curve(gpu::kDisplayReinhard, c),
             glm::dvec3(reinhard(0.18), reinhard(2.0), reinhard(40.0)), "reinhard");
}

TEST(Display, AcesAtZeroOneLargeAndPublishedPoints) {
  EXPECT_EQ(curve(gpu::kDisplayAces, grey(0.0f)).x, 0.0f); // 0 / e
  // At 1: (2.51 + 0.03) / (2.43 + 0.59 + 0.14) = 2.54 / 3.16.
  EXPECT_NEAR(curve(gpu::kDisplayAces, grey(1.0f)).x, 2.54 / 3.16, kTolerance);
  // Middle grey 0.18: 0.086724 / 0.324932, by hand from the published constants.
  EXPECT_NEAR(curve(gpu::kDisplayAces, grey(0.18f)).x, 0.086724 / 0.324932, kTolerance);
  // The fit reaches 1 at the root of 0.08x² − 0.56x − 0.14 (x ≈ 7.2417) and is clamped above.
  const double one = (0.56 + std::sqrt(0.56 * 0.56 + 4 * 0.08 * 0.14)) / (2 * 0.08);
  EXPECT_LT(curve(gpu::kDisplayAces, grey(float(one * 0.99))).x, 1.0f);
  EXPECT_EQ(curve(gpu::kDisplayAces, grey(float(one * 1.01))).x, 1.0f);
  EXPECT_EQ(curve(gpu::kDisplayAces, grey(1e6f)).x, 1.0f);
  const glm::vec3 c(0.05f, 0.5f, 3.0f);
  expectNear(curve(gpu::kDisplayAces, c), glm::dvec3(aces(0.05), aces(0.5), aces(3.0)), "aces");
}

TEST(Display, NeutralAtZeroOneLargeAndTheSpecificationsFormulas) {
  EXPECT_EQ(curve(gpu::kDisplayNeutral, grey(0.0f)).x, 0.0f); // f(0) = 0
  // Below compression the colour only loses F90 = 0.04: middle grey 0.18 -> 0.14.
  EXPECT_NEAR(curve(gpu::kDisplayNeutral, grey(0.18f)).x, 0.14, kTolerance);
  // White: p = 0.96, p_n = 1 − 0.0576/0.44 (all channels equal: no desaturation to see).
  EXPECT_NEAR(curve(gpu::kDisplayNeutral, grey(1.0f)).x, 1.0 - 0.0576 / 0.44, kTolerance);
  EXPECT_NEAR(curve(gpu::kDisplayNeutral, grey(1e5f)).x, 1.0, 1e-5);
  for (glm::vec3 c : {glm::vec3(1.0f, 0.5f, 0.25f), glm::vec3(0.05f, 0.3f, 0.02f),
                      glm::vec3(4.0f, 0.01f, 0.7f), glm::vec3(0.7f, 0.75f, 0.79f)})
    expectNear(curve(gpu::kDisplayNeutral, c), neutral(glm::dvec3(c)), "neutral");
}

TEST(Display, EveryCurveIsMonotonicAndStaysInZeroToOne) {
  std::mt19937 rng(19);
  std::uniform_real_distribution<float> u(0.0f, 50.0f);
  for (std::uint32_t k :
       {gpu::kDisplayNone, gpu::kDisplayReinhard, gpu::kDisplayAces, gpu::kDisplayNeutral}) {
    float previous = -1.0f;
    for (int i = 0; i <= 4000; ++i) { // greys 0 … 100 (0.025 apart)
      const float y = curve(k, grey(0.025f * float(i))).x;
      EXPECT_GE(y, previous) << "curve " << k << " at " << 0.025f * float(i);
      previous = y;
    }
    for (int i = 0; i < 1000; ++i) {
      const glm::vec3 y = curve(k, glm::vec3(u(rng), u(rng), u(rng)));
      for (int c = 0; c < 3; ++c) {
        EXPECT_GE(y[c], 0.0f) << k;
        EXPECT_LE(y[c], 1.0f) << k;
      }
    }
  }
}

// Exposure multiplies by 2^stops before the curve; `none` then only clamps. A float target, and
// `none` at 0 stops, get no transform at all (the pipelines compile none in).
TEST(Display, ExposureScalesByPowersOfTwoAndNoneAtZeroIsLinear) {
  Output o;
  EXPECT_EQ(displayCurve(o, false), gpu::kDisplayLinear);
  EXPECT_EQ(displayedColor(o, glm::vec3(3.0f, 0.5f, -1.0f)), glm::vec3(3.0f, 0.5f, -1.0f));
  o.exposure = 1.0f;
  EXPECT_EQ(displayCurve(o, false), gpu::kDisplayNone);
  EXPECT_EQ(displayCurve(o, true), gpu::kDisplayLinear);
  EXPECT_EQ(displayedColor(o, glm::vec3(0.25f, 0.5f, 3.0f)), glm::vec3(0.5f, 1.0f, 1.0f));
  o.exposure = -2.0f;
  o.tonemap = Tonemap::Reinhard;
  EXPECT_EQ(displayCurve(o, false), gpu::kDisplayReinhard);
  EXPECT_NEAR(displayedColor(o, grey(4.0f)).x, 0.5, kTolerance); // 4 · 2^-2 = 1 -> 1/2
  EXPECT_EQ(exposureScale(3.0f), 8.0f);
  EXPECT_EQ(exposureScale(-16.0f), 1.0f / 65536.0f);
  ImageF image{
      .width = 2, .height = 1, .pixels = {glm::vec4(4.0f, 0.0f, 12.0f, 0.25f), glm::vec4(0.0f)}};
  applyDisplayTransform(o, image);
  EXPECT_NEAR(image.pixels[0].x, 0.5, kTolerance);
  EXPECT_NEAR(image.pixels[0].z, 0.75, kTolerance);
  EXPECT_EQ(image.pixels[0].w, 0.25f) << "alpha (coverage) is kept";
  EXPECT_EQ(image.pixels[1], glm::vec4(0.0f));
}

} // namespace
} // namespace sl
