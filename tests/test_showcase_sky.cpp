// The showcase's sky (data/scenes/showcase/sky.exr, baked by scripts/make_sky.py) against the
// closed form it claims to be: Preetham, Shirley and Smits, "A Practical Analytic Model for
// Daylight" (SIGGRAPH 1999), written here again in double from the paper's appendix A.2, not
// from the script. The file is read back by OpenImageIO; the sun's direction is the showcase
// scenes' sun light, so a sky and a shadow that disagree fail here too.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <OpenImageIO/imageio.h>

#include "io/scene_loader.h"

namespace sl {
namespace {

namespace fs = std::filesystem;

const fs::path kShowcase = fs::path(SHADELAB_SOURCE_DIR) / "data/scenes/showcase";
constexpr double kPi = 3.14159265358979323846;
// The turbidity the shipped sky was baked with (make_sky.py's default, recorded in the file's
// "shadelab:sky" attribute, which the test also checks).
constexpr double kTurbidity = 3.0;
constexpr double kSunRadiusDeg = 1.2; // make_sky.py's --sun-radius default

struct Sky {
  int width = 0, height = 0;
  std::vector<float> rgb;
  std::string description;
  glm::dvec3 texel(int x, int y) const {
    const float *p = &rgb[3 * (static_cast<std::size_t>(y) * width + x)];
    return {p[0], p[1], p[2]};
  }
  // The world direction through texel (x, y)'s centre (docs/scene-format.md, environment
  // "image": u = 0.5 + atan2(d.x, -d.z)/2π, v = θ/π from +y).
  glm::dvec3 direction(int x, int y) const {
    const double phi = ((x + 0.5) / width - 0.5) * 2 * kPi;
    const double theta = (y + 0.5) / height * kPi;
    return {std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi)};
  }
};

Sky readSky() {
  Sky sky;
  const std::string path = (kShowcase / "sky.exr").string();
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    ADD_FAILURE() << path << ": " << OIIO::geterror();
    return sky;
  }
  const OIIO::ImageSpec &spec = in->spec();
  sky.width = spec.width;
  sky.height = spec.height;
  sky.description = spec.get_string_attribute("shadelab:sky");
  sky.rgb.resize(static_cast<std::size_t>(sky.width) * sky.height * 3);
  EXPECT_EQ(spec.nchannels, 3);
  EXPECT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, sky.rgb.data()));
  return sky;
}

// The direction towards the sun: minus the direction of the showcase scene's shadowing
// directional light.
glm::dvec3 sceneSun(const std::string &file) {
  Result<Scene> scene = loadSceneFile((kShowcase / file).string());
  EXPECT_TRUE(scene) << scene.error().message;
  if (!scene) return {};
  for (const Light &l : scene->lights)
    if (l.type == LightType::Directional && l.shadows.enabled) return -glm::dvec3(l.direction);
  ADD_FAILURE() << file << ": no directional light with shadows";
  return {};
}

// Rec. 709 primaries, D65: linear sRGB to CIE XYZ (IEC 61966-2-1).
glm::dvec3 toXyz(glm::dvec3 c) {
  return {0.4124 * c.x + 0.3576 * c.y + 0.1805 * c.z, 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z,
          0.0193 * c.x + 0.1192 * c.y + 0.9505 * c.z};
}

// Perez et al.'s distribution with Preetham's luminance coefficients (appendix A.2, Y row).
double perezY(double cosTheta, double gamma) {
  const double T = kTurbidity;
  const double A = 0.1787 * T - 1.4630, B = -0.3554 * T + 0.4275, C = -0.0227 * T + 5.3251,
               D = 0.1206 * T - 2.5771, E = -0.0670 * T + 0.3703;
  return (1 + A * std::exp(B / cosTheta)) *
         (1 + C * std::exp(D * gamma) + E * std::cos(gamma) * std::cos(gamma));
}

// Luminance relative to the zenith's: Y(θ, γ) / Y_z = F(θ, γ) / F(0, θs).
double relativeLuminance(const glm::dvec3 &d, const glm::dvec3 &sun) {
  const double gamma = std::acos(glm::clamp(glm::dot(d, sun), -1.0, 1.0));
  return perezY(d.y, gamma) / perezY(1.0, std::acos(sun.y));
}

TEST(ShowcaseSky, LuminanceFollowsPreethamAcrossTheSky) {
  const Sky sky = readSky();
  ASSERT_EQ(sky.width, 2 * sky.height);
  EXPECT_NE(sky.description.find("turbidity 3,"), std::string::npos) << sky.description;
  const glm::dvec3 sun = sceneSun("gallery.json");
  // Rows from just below the zenith to 2.5° above the horizon, eight azimuths each: the sky's
  // brightening towards the horizon and the circumsolar glow, away from the disc itself.
  int compared = 0;
  double worst = 0;
  for (double elevation : {89.0, 60.0, 30.0, 10.0, 2.5}) {
    const int y = static_cast<int>((90.0 - elevation) / 180.0 * sky.height);
    for (int k = 0; k < 8; ++k) {
      const int x = k * sky.width / 8 + 5;
      const glm::dvec3 d = sky.direction(x, y);
      if (std::acos(glm::dot(d, sun)) < glm::radians(3 * kSunRadiusDeg)) continue;
      const double expected = relativeLuminance(d, sun);
      const double got = toXyz(sky.texel(x, y)).y;
      // Half floats keep 11 bits (4.9e-4 relative) and the script's 4-digit matrices add about
      // 1e-4: measured worst 4.1e-4.
      EXPECT_NEAR(got / expected, 1.0, 1e-3) << "elevation " << elevation << " texel " << x << ","
                                             << y << ": " << got << " vs " << expected;
      worst = std::max(worst, std::abs(got / expected - 1));
      ++compared;
    }
  }
  EXPECT_GE(compared, 36);
  std::printf("worst relative error %.2e over %d texels\n", worst, compared);
}

TEST(ShowcaseSky, ZenithToHorizonRatioAndZenithColourAreThePapers) {
  const Sky sky = readSky();
  ASSERT_GT(sky.height, 0);
  const glm::dvec3 sun = sceneSun("gallery.json");
  // The anti-solar side, where the ratio is the pure gradation term: zenith row vs 2.5° above
  // the horizon.
  const double antiSolar = std::atan2(-sun.x, sun.z); // azimuth of -sun, as atan2(d.x, -d.z)
  const int x = static_cast<int>((antiSolar / (2 * kPi) + 0.5) * sky.width);
  const int yHorizon = static_cast<int>((87.5 / 180.0) * sky.height);
  const glm::dvec3 dz = sky.direction(x, 0), dh = sky.direction(x, yHorizon);
  const double ratio = toXyz(sky.texel(x, 0)).y / toXyz(sky.texel(x, yHorizon)).y;
  // Tolerances about twice the measured agreement (half floats): 5.1e-4 on the ratio, 3.3e-4 on
  // the zenith's luminance, 5.4e-5 on its chromaticity.
  EXPECT_NEAR(ratio / (relativeLuminance(dz, sun) / relativeLuminance(dh, sun)), 1.0, 1e-3);
  // The zenith is Y = 1 and has Preetham's zenith chromaticity (appendix A.2's polynomials in T
  // and θs; at T = 3 and a sun 32° high (0.2444, 0.2517): a blue sky).
  const double ts = std::acos(sun.y), T = kTurbidity;
  const double xz = T * T * (0.00166 * ts * ts * ts - 0.00375 * ts * ts + 0.00209 * ts) +
                    T * (-0.02903 * ts * ts * ts + 0.06377 * ts * ts - 0.03202 * ts + 0.00394) +
                    (0.11693 * ts * ts * ts - 0.21196 * ts * ts + 0.06052 * ts + 0.25886);
  const double yz = T * T * (0.00275 * ts * ts * ts - 0.00610 * ts * ts + 0.00317 * ts) +
                    T * (-0.04214 * ts * ts * ts + 0.08970 * ts * ts - 0.04153 * ts + 0.00516) +
                    (0.15346 * ts * ts * ts - 0.26756 * ts * ts + 0.06670 * ts + 0.26688);
  const glm::dvec3 zenith = toXyz(sky.texel(x, 0));
  const double sum = zenith.x + zenith.y + zenith.z;
  EXPECT_NEAR(zenith.y / relativeLuminance(dz, sun), 1.0, 1e-3);
  EXPECT_NEAR(zenith.x / sum, xz, 1.5e-4);
  EXPECT_NEAR(zenith.y / sum, yz, 1.5e-4);
}

TEST(ShowcaseSky, TheSunIsTheBrightestPlaceAndWhereEveryShowcaseSunLightComesFrom) {
  const Sky sky = readSky();
  ASSERT_GT(sky.height, 0);
  int bestX = 0, bestY = 0;
  double best = -1, brightestAwayFromSun = 0;
  const glm::dvec3 sun = sceneSun("gallery.json");
  for (int y = 0; y < sky.height; ++y)
    for (int x = 0; x < sky.width; ++x) {
      const double l = toXyz(sky.texel(x, y)).y;
      if (l > best) best = l, bestX = x, bestY = y;
      if (std::acos(glm::dot(sky.direction(x, y), sun)) > glm::radians(2 * kSunRadiusDeg))
        brightestAwayFromSun = std::max(brightestAwayFromSun, l);
    }
  // The brightest texel lies in the disc round the scene's sun, and the disc outshines the rest
  // of the sky (40× the zenith against the circumsolar glow's few times).
  const double offSun = glm::degrees(std::acos(glm::dot(sky.direction(bestX, bestY), sun)));
  EXPECT_LT(offSun, kSunRadiusDeg);
  EXPECT_GT(best, 4 * brightestAwayFromSun);
  for (const auto &entry : fs::directory_iterator(kShowcase))
    if (entry.path().extension() == ".json") {
      const glm::dvec3 s = sceneSun(entry.path().filename().string());
      EXPECT_GT(glm::dot(s, sun), std::cos(glm::radians(0.1))) << entry.path();
    }
}

} // namespace
} // namespace sl
