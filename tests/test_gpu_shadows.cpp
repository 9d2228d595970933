// Shadow maps (docs/shadows.md) against the exact reference's shadow rays: a box on a plane under
// a directional, a spot and a point light matches outside a band of one shadow-map texel at the
// shadow edge; the lit plane shows no acne at light elevations of 10°–85°; a scene without
// shadows has no shadow pass and no shadow code; the loader's rules.
#include <cmath>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "gpu_fixture.h"
#include "reference/exact_reference.h"
#include "render/features.h"
#include "io/scene_loader.h"

namespace sl::test {
namespace {

// data/scenes/box_on_plane.json: a 0.8 box standing on a 4×4 plane of 32×32 quads, seen from
// above and in front, with its ambient light only (each test adds the light it is about).
Scene boxOnPlane(std::uint32_t size = 160) {
  Result<Scene> loaded =
      loadSceneFile(std::string(SHADELAB_SOURCE_DIR) + "/data/scenes/box_on_plane.json");
  EXPECT_TRUE(loaded.ok()) << loaded.error().message;
  Scene s = std::move(*loaded);
  s.output.width = s.output.height = size;
  s.lights.resize(1);
  return s;
}

Light shadowed(LightType type, float elevationDegrees = 50.0f) {
  Light l;
  l.type = type;
  l.diffuse = {0.9f, 0.85f, 0.8f};
  l.specular = glm::vec3(0.5f);
  l.shadows.enabled = true;
  l.shadows.resolution = 1024;
  l.shadows.pcf = 1;
  const float e = glm::radians(elevationDegrees);
  const glm::vec3 towardLight(std::cos(e) * 0.8f, std::sin(e), std::cos(e) * 0.6f);
  if (type == LightType::Directional) {
    l.direction = -towardLight;
  } else {
    l.position = towardLight * 3.5f;
    l.direction = glm::normalize(-l.position);
    l.attenuation = {1.0f, 0.05f, 0.01f};
    l.cutoffDegrees = 40.0f;
  }
  return l;
}

struct BandComparison {
  std::size_t compared = 0, band = 0, above = 0, shadowPixels = 0;
  float maxError = 0;
};

// GPU against the exact reference where both cover a pixel, away from coverage edges and outside
// the shadow band; `shadowPixels` counts pixels the shadow darkens in the reference.
BandComparison compareOutsideBand(const ImageF &gpu, const ExactReferenceResult &ref,
                                  const ImageF &unshadowed, float tolerance) {
  BandComparison c;
  const int w = int(ref.image.width), h = int(ref.image.height);
  for (int y = 1; y < h - 1; ++y)
    for (int x = 1; x < w - 1; ++x) {
      bool edge = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          edge |= (ref.image.at(x + dx, y + dy).a > 0.5f) != (ref.image.at(x, y).a > 0.5f);
      if (edge || ref.image.at(x, y).a < 0.5f || gpu.at(x, y).a < 0.5f) continue;
      if (ref.shadowBand[std::size_t(y) * w + x]) {
        ++c.band;
        continue;
      }
      const glm::vec3 r(ref.image.at(x, y)), g(gpu.at(x, y)), u(unshadowed.at(x, y));
      if (glm::length(u - r) > 0.05f) ++c.shadowPixels;
      const glm::vec3 d = glm::abs(g - r);
      const float e = std::max({d.x, d.y, d.z});
      c.maxError = std::max(c.maxError, e);
      c.above += e > tolerance ? 1u : 0u;
      ++c.compared;
    }
  return c;
}

struct ShadowCase {
  const char *name;
  LightType type;
  float cutoff; // spot only; > kMaxSpotShadowCutoff takes a cube
};

class ShadowMaps : public GpuTest, public ::testing::WithParamInterface<ShadowCase> {};

TEST_P(ShadowMaps, MatchShadowRaysOutsideAOneTexelBand) {
  const ShadowCase p = GetParam();
  Scene s = boxOnPlane();
  Light l = shadowed(p.type);
  l.cutoffDegrees = p.cutoff;
  s.lights.push_back(l);
  const ImageF gpu = render(s);
  const ExactReferenceResult ref = renderExactReference(s, {.shadowBandTexels = 1.0});
  Scene open = s;
  open.lights.back().shadows.enabled = false;
  const ImageF unshadowed = renderExactReference(open).image;
  const BandComparison c = compareOutsideBand(gpu, ref, unshadowed, 0.01f);
  RecordProperty("band_pixels", int(c.band));
  RecordProperty("max_error", fmt::format("{:.4g}", c.maxError));
  fmt::print("{}: {} compared, {} in the band, {} shadowed, {} above 0.01, max error {:.4g}\n",
             p.name, c.compared, c.band, c.shadowPixels, c.above, c.maxError);
  EXPECT_GT(c.shadowPixels, 400u) << "the box casts no visible shadow: the test shows nothing";
  EXPECT_LT(c.band, c.compared / 10) << "the band hides too much of the image";
  EXPECT_LE(c.above, c.compared / 2000) << "pixels outside the band differ by more than 0.01";
  for (const glm::vec4 &px : gpu.pixels) ASSERT_TRUE(std::isfinite(px.r + px.g + px.b + px.a));
  (void)writeImage(testOutputDir() / fmt::format("shadow_{}.png", p.name), gpu);
}

INSTANTIATE_TEST_SUITE_P(BoxOnPlane, ShadowMaps,
                         ::testing::Values(ShadowCase{"directional", LightType::Directional, 45.0f},
                                           ShadowCase{"spot", LightType::Spot, 40.0f},
                                           ShadowCase{"wide_spot_cube", LightType::Spot, 75.0f},
                                           ShadowCase{"point_cube", LightType::Point, 45.0f}),
                         [](const auto &info) { return std::string(info.param.name); });

// Acne: a lit receiver shadowing itself. With the default bias (1 texel, slope 1) and PCF 3, the
// plane where the shadow rays say it is lit (outside the penumbra band) must equal the same
// render without shadows, at every elevation from grazing 10° to nearly overhead 85°.
class ShadowAcne : public GpuTest, public ::testing::WithParamInterface<float> {
protected:
  // Counts darkened pixels of the lit plane (outside the shadow band and away from the box),
  // comparing a render with shadows to one without. unbiased: the negative control, no bias.
  void check(float elevation, bool unbiased);
};

void ShadowAcne::check(float elevation, bool unbiased) {
  Scene s = boxOnPlane(128);
  Light l = shadowed(LightType::Directional, elevation);
  l.shadows = LightShadows{.enabled = true}; // the defaults
  if (unbiased) l.shadows.bias = l.shadows.slopeBias = l.shadows.normalOffset = 0.0f;
  s.lights.push_back(l);
  Scene open = s;
  open.lights.back().shadows.enabled = false;
  const ImageF gpu = render(s), gpuOpen = render(open);
  const ExactReferenceResult ref = renderExactReference(s, {.shadowBandTexels = 3.0});
  const ImageF refOpen = renderExactReference(open).image;
  Scene boxOnly = open; // where the box is: the plane is what the test is about
  boxOnly.objects.erase(boxOnly.objects.begin());
  const ImageF box = renderExactReference(boxOnly).image;
  // The box's pixels and their neighbours: silhouettes rasterise differently by a sub-pixel amount.
  std::vector<bool> nearBox(box.pixels.size(), false);
  const int w = int(box.width), h = int(box.height);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (x + dx >= 0 && x + dx < w && y + dy >= 0 && y + dy < h &&
              box.at(x + dx, y + dy).a > 0.0f)
            nearBox[std::size_t(y) * w + x] = true;
  std::size_t litPlane = 0, acne = 0;
  float worst = 0;
  for (std::size_t i = 0; i < gpu.pixels.size(); ++i) {
    if (ref.image.pixels[i].a < 0.5f || nearBox[i] || ref.shadowBand[i]) continue;
    // Lit in the reference: the shadow changes nothing there.
    if (glm::length(glm::vec3(ref.image.pixels[i] - refOpen.pixels[i])) > 1e-6f) continue;
    ++litPlane;
    const float d = glm::length(glm::vec3(gpu.pixels[i] - gpuOpen.pixels[i]));
    worst = std::max(worst, d);
    acne += d > 1e-3f ? 1u : 0u;
  }
  fmt::print("elevation {}°: {} lit pixels, {} darkened, worst {:.3g}\n", elevation, litPlane, acne,
             worst);
  EXPECT_GT(litPlane, gpu.pixels.size() / 5);
  if (unbiased)
    EXPECT_GT(acne, litPlane / 10) << "without bias the plane should shadow itself: the test "
                                      "cannot see acne";
  else
    EXPECT_EQ(acne, 0u) << "lit pixels darkened by their own shadow (acne), worst " << worst;
}

TEST_P(ShadowAcne, NoneOnTheLitPlane) { check(GetParam(), false); }
// The negative control: with no bias the same count finds acne, so the test above can fail.
TEST_P(ShadowAcne, WithoutBiasIsFound) { check(GetParam(), true); }

INSTANTIATE_TEST_SUITE_P(Elevations, ShadowAcne,
                         ::testing::Values(10.0f, 20.0f, 30.0f, 45.0f, 60.0f, 75.0f, 85.0f),
                         [](const auto &info) { return fmt::format("deg{}", int(info.param)); });

// Every method shades with the shadow: finite, and darker where the box's shadow falls.
TEST_F(GpuTest, ShadowsInEveryMethodAreFiniteAndDarken) {
  Scene s = boxOnPlane(96);
  ASSERT_EQ(s.objects[0].mesh.planeSubdivisions, glm::uvec2(32, 32)); // vertices in the shadow
  s.lights.push_back(shadowed(LightType::Directional));
  Scene open = s;
  open.lights.back().shadows.enabled = false;
  for (ShadingMethod m : kAllShadingMethods) {
    SCOPED_TRACE(toString(m));
    const ImageF a = render(s, {.shading = m}), b = render(open, {.shading = m});
    double sumA = 0, sumB = 0;
    for (std::size_t i = 0; i < a.pixels.size(); ++i) {
      ASSERT_TRUE(std::isfinite(a.pixels[i].r + a.pixels[i].g + a.pixels[i].b));
      ASSERT_LE(a.pixels[i].r, b.pixels[i].r + 1e-5f) << "a shadow brightened a pixel";
      sumA += a.pixels[i].r;
      sumB += b.pixels[i].r;
    }
    EXPECT_LT(sumA, 0.99 * sumB) << "no visible shadow";
  }
}

// Only what a scene uses: no shadow pass and no shadow code without a shadowed light; one shadow
// pipeline and shadow code in the lit pipelines with one. Moving the light compiles nothing.
TEST_F(GpuTest, ShadowPassAndCodeOnlyWithShadowedLights) {
  Scene s = boxOnPlane(48);
  Light l = shadowed(LightType::Directional);
  l.shadows.enabled = false;
  s.lights.push_back(l);
  render(s);
  for (const PipelineCreation &c : renderer.creations) {
    EXPECT_NE(c.name.rfind("shadow", 0), 0u) << "a shadow pipeline without shadows";
    EXPECT_EQ(c.name.find("shadows"), std::string::npos) << c.name;
  }
  for (const std::string &pass : framePasses(deriveFeatures(s)))
    EXPECT_EQ(pass.rfind("shadow", 0), std::string::npos) << pass;

  s.lights.back().shadows.enabled = true;
  const std::size_t before = renderer.creations.size();
  render(s);
  std::size_t shadowPipelines = 0, shadedWithShadows = 0;
  for (std::size_t i = before; i < renderer.creations.size(); ++i) {
    const std::string &name = renderer.creations[i].name;
    shadowPipelines += name.rfind("shadow (depth", 0) == 0 ? 1u : 0u;
    shadedWithShadows += name.find(" shadows") != std::string::npos ? 1u : 0u;
  }
  EXPECT_EQ(shadowPipelines, 1u);
  EXPECT_GE(shadedWithShadows, 1u);
  const std::vector<std::string> passes = framePasses(deriveFeatures(s));
  ASSERT_FALSE(passes.empty());
  EXPECT_EQ(passes.front().rfind("shadow", 0), 0u) << passes.front();

  const std::size_t created = renderer.creations.size();
  s.lights.back().direction = glm::normalize(glm::vec3(0.3f, -1.0f, 0.2f));
  render(s);
  EXPECT_EQ(renderer.creations.size(), created) << "moving a shadowed light compiled a pipeline";
}

Result<Scene> loadText(const std::string &text) { return parseScene(text, "shadows.json"); }

TEST(ShadowSettings, ParseAndRefuseBadValues) {
  const std::string head = R"({"objects": [], "lights": [)";
  Result<Scene> a = loadText(head + R"({"type": "directional", "direction": [0,-1,0],
      "shadows": true}]})");
  ASSERT_TRUE(a.ok()) << a.error().message;
  EXPECT_TRUE(a->lights[0].shadows.enabled);
  EXPECT_EQ(a->lights[0].shadows.resolution, 1024u);
  Result<Scene> b = loadText(head + R"({"type": "spot", "position": [0,2,0], "direction": [0,-1,0],
      "shadows": {"resolution": 512, "bias": 2, "slope_bias": 0.5, "pcf": 5}}]})");
  ASSERT_TRUE(b.ok()) << b.error().message;
  EXPECT_EQ(b->lights[0].shadows.resolution, 512u);
  EXPECT_FLOAT_EQ(b->lights[0].shadows.bias, 2.0f);
  EXPECT_FLOAT_EQ(b->lights[0].shadows.slopeBias, 0.5f);
  EXPECT_EQ(b->lights[0].shadows.pcf, 5u);
  struct Bad {
    const char *light, *expect;
  };
  for (const Bad &bad : {
           Bad{R"({"type": "point", "shadows": {"pcf": 4}})", "must be odd"},
           Bad{R"({"type": "point", "shadows": {"resolution": 100000}})", "must be ≤ 8192"},
           Bad{R"({"type": "point", "shadows": {"bias": -1}})", "must be ≥ 0"},
           Bad{R"({"type": "point", "shadows": {"blur": 1}})", "unknown field"},
           Bad{R"({"type": "point", "shadows": "yes"})", "must be true, false or an object"},
           Bad{R"({"type": "ambient", "shadows": true})", "does not apply"},
       }) {
    Result<Scene> r = loadText(head + bad.light + "]}");
    ASSERT_FALSE(r.ok()) << bad.light;
    EXPECT_NE(r.error().message.find(bad.expect), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find("shadows.json"), std::string::npos) << r.error().message;
  }
  std::string five = head;
  for (int i = 0; i < 5; ++i)
    five += std::string(i ? "," : "") + R"({"type": "point", "shadows": true})";
  Result<Scene> many = loadText(five + "]}");
  ASSERT_FALSE(many.ok());
  EXPECT_NE(many.error().message.find("too many shadow maps"), std::string::npos)
      << many.error().message;
}

} // namespace
} // namespace sl::test
