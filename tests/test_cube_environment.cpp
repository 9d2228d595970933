// Cube environments ("type": "cube"): six face files resampled at load time into the
// equirectangular image of an image environment (texture/cube_faces.h). The expected values are
// computed here independently: the face selection from the Vulkan specification's table, the
// direction of an equirect texel from environment.h's mapping inverted by hand.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "image/image_io.h"
#include "io/scene_loader.h"
#include "io/scene_writer.h"
#include "shading/lighting.h"
#include "texture/cube_faces.h"
#include "texture/texture_image.h"
#include "texture/texture_sampler.h"

namespace sl {
namespace {

namespace fs = std::filesystem;

constexpr const char *kFaceKeys[6] = {"px", "nx", "py", "ny", "pz", "nz"};

fs::path outputDir(const std::string &name) {
  const fs::path dir = fs::path(SHADELAB_TEST_OUTPUT_DIR) / "cube_environment" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void writeText(const fs::path &path, const std::string &text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// An 8-bit sRGB face of one colour (codes), width × height.
void writeSolidFace(const fs::path &path, std::uint32_t width, std::uint32_t height,
                    std::array<std::uint8_t, 3> code) {
  std::vector<std::uint8_t> rgba;
  for (std::uint32_t t = 0; t < width * height; ++t)
    rgba.insert(rgba.end(), {code[0], code[1], code[2], 255});
  ASSERT_TRUE(writeImage8(path, width, height, rgba).ok()) << path;
}

// A float face whose texel (i, j) holds ((i + 0.5)/n, (j + 0.5)/n, tag): bilinear sampling of it
// at (s, t) returns (s, t) exactly, clamped to the texel centres at the edges.
void writeGradientFace(const fs::path &path, std::uint32_t n, float tag) {
  ImageF image = makeImage(n, n);
  for (std::uint32_t j = 0; j < n; ++j)
    for (std::uint32_t i = 0; i < n; ++i)
      image.at(i, j) = glm::vec4((i + 0.5f) / n, (j + 0.5f) / n, tag, 1.0f);
  ASSERT_TRUE(writeImage(path, image).ok()) << path;
}

// A scene whose environment is the cube with faces DIR/KEY.EXT.
std::string cubeScene(const std::string &ext, const std::string &extra = "") {
  std::string faces;
  for (const char *k : kFaceKeys)
    faces += fmt::format("{}\"{}\": \"{}.{}\"", faces.empty() ? "" : ", ", k, k, ext);
  return fmt::format(R"({{"environment": {{"type": "cube", "faces": {{{}}}{}}}}})", faces, extra);
}

Result<Scene> loadCube(const fs::path &dir, const std::string &text) {
  writeText(dir / "scene.json", text);
  return loadSceneFile(dir / "scene.json");
}

CpuTexture environmentTexture(const Scene &s) {
  Result<CpuTexture> t = makeCpuTexture(s.images.at(s.environment.image), false);
  EXPECT_TRUE(t.ok());
  return t ? std::move(*t) : CpuTexture{};
}

// The face direction d meets and (s, t) on it, from the Vulkan specification's table "Cube map
// face selection" (major axis → layer, sc, tc, ma), written out row by row.
struct FaceHit {
  int face;
  double s, t;
};
FaceHit specCubeLookup(glm::dvec3 d) {
  struct Row {
    int axis;
    double sign;
    glm::dvec3 sc, tc; // sc = dot(sc, d), tc = dot(tc, d)
  };
  const Row rows[6] = {{0, +1, {0, 0, -1}, {0, -1, 0}}, {0, -1, {0, 0, +1}, {0, -1, 0}},
                       {1, +1, {+1, 0, 0}, {0, 0, +1}}, {1, -1, {+1, 0, 0}, {0, 0, -1}},
                       {2, +1, {+1, 0, 0}, {0, -1, 0}}, {2, -1, {-1, 0, 0}, {0, -1, 0}}};
  const glm::dvec3 a = glm::abs(d);
  const int axis = a.x >= a.y && a.x >= a.z ? 0 : a.y >= a.z ? 1 : 2;
  const int face = 2 * axis + (d[axis] >= 0.0 ? 0 : 1);
  const double ma = a[axis];
  return {face, 0.5 * (glm::dot(rows[face].sc, d) / ma + 1.0),
          0.5 * (glm::dot(rows[face].tc, d) / ma + 1.0)};
}

TEST(CubeEnvironment, EachAxisSeesItsFacesColour) {
  const fs::path dir = outputDir("axes");
  const std::array<std::array<std::uint8_t, 3>, 6> codes{{{200, 30, 30},
                                                          {30, 200, 30},
                                                          {30, 30, 200},
                                                          {200, 200, 30},
                                                          {30, 200, 200},
                                                          {200, 30, 200}}};
  for (int k = 0; k < 6; ++k)
    writeSolidFace(dir / (std::string(kFaceKeys[k]) + ".png"), 8, 8, codes[k]);
  Result<Scene> s = loadCube(dir, cubeScene("png", R"(, "intensity": 2)"));
  ASSERT_TRUE(s.ok()) << s.error().message;
  ASSERT_TRUE(s->environment.enabled);
  EXPECT_EQ(s->environment.type, EnvironmentType::Image);
  EXPECT_FLOAT_EQ(s->environment.intensity, 2.0f);
  const TextureImage &image = s->images.at(s->environment.image);
  EXPECT_EQ(image.width, 32u); // 4 × the face size
  EXPECT_EQ(image.height, 16u);
  EXPECT_EQ(image.encoding, TextureImage::Encoding::Float32);
  const CpuTexture texture = environmentTexture(*s);
  const glm::dvec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int k = 0; k < 6; ++k) {
    // What the renderers see: environment.h's direction → uv, then the environment sampler.
    const glm::dvec3 seen =
        sampleEnvironmentImage(&texture, glm::dvec2(shading::equirectUv(glm::vec3(axes[k]))));
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(seen[c], srgbToLinear(codes[k][c] / 255.0), 1e-6)
          << "face " << kFaceKeys[k] << " channel " << c;
  }
}

// Every equirect texel, looked up through environment.h's mapping at the direction through its
// centre, holds the bilinear sample of the face the specification's table picks, at (s, t).
// Tolerance 1e-5: float uv and float texels (the exact answer differs from it by rounding only).
TEST(CubeEnvironment, GradientFacesMapTexelAccurately) {
  const fs::path dir = outputDir("gradient");
  constexpr std::uint32_t n = 16;
  for (int k = 0; k < 6; ++k)
    writeGradientFace(dir / (std::string(kFaceKeys[k]) + ".exr"), n, (k + 1) / 8.0f);
  Result<Scene> s = loadCube(dir, cubeScene("exr"));
  ASSERT_TRUE(s.ok()) << s.error().message;
  const CpuTexture texture = environmentTexture(*s);
  const CpuTextureLevel &level = texture.levels.at(0);
  ASSERT_EQ(level.width, 4 * n);
  ASSERT_EQ(level.height, 2 * n);
  const double lo = 0.5 / n, hi = 1.0 - 0.5 / n;
  int worstCount = 0;
  for (std::uint32_t j = 0; j < level.height; ++j)
    for (std::uint32_t i = 0; i < level.width; ++i) {
      const glm::dvec2 uv((i + 0.5) / level.width, (j + 0.5) / level.height);
      // environment.h: u = 0.5 + atan(d.x, −d.z)/2π, v = θ/π with θ the angle from +y.
      const double phi = 2.0 * std::numbers::pi * (uv.x - 0.5), theta = std::numbers::pi * uv.y;
      const glm::dvec3 d(std::sin(theta) * std::sin(phi), std::cos(theta),
                         -std::sin(theta) * std::cos(phi));
      const glm::vec2 back = shading::equirectUv(glm::vec3(d));
      ASSERT_NEAR(back.x, uv.x, 1e-6) << "column convention at texel " << i << "," << j;
      ASSERT_NEAR(back.y, uv.y, 1e-6) << "row convention at texel " << i << "," << j;
      const FaceHit hit = specCubeLookup(d);
      const glm::dvec3 expected(std::clamp(hit.s, lo, hi), std::clamp(hit.t, lo, hi),
                                (hit.face + 1) / 8.0);
      const glm::dvec3 stored(glm::vec3(level.texel(i, j)));
      const glm::dvec3 seen = sampleEnvironmentImage(&texture, glm::dvec2(back));
      if (glm::length(stored - expected) > 1e-5 || glm::length(seen - expected) > 1e-5) {
        if (++worstCount <= 5)
          ADD_FAILURE() << "texel " << i << "," << j << " face " << kFaceKeys[hit.face]
                        << " expected (" << expected.x << ", " << expected.y << ", " << expected.z
                        << ") stored (" << stored.x << ", " << stored.y << ", " << stored.z
                        << ") seen (" << seen.x << ", " << seen.y << ", " << seen.z << ")";
      }
    }
  EXPECT_EQ(worstCount, 0);
}

TEST(CubeEnvironment, FaceCoordinatesFollowTheSpecTable) {
  // Points well inside each face, and the face centres.
  for (double x : {-0.9, -0.3, 0.0, 0.4})
    for (double y : {-0.8, 0.0, 0.6})
      for (int k = 0; k < 6; ++k) {
        glm::dvec3 d;
        const int axis = k / 2;
        d[axis] = k % 2 == 0 ? 1.7 : -1.7;
        d[(axis + 1) % 3] = x;
        d[(axis + 2) % 3] = y;
        const CubeFaceCoord c = cubeFaceCoord(d);
        const FaceHit hit = specCubeLookup(d);
        EXPECT_EQ(int(c.face), hit.face);
        EXPECT_NEAR(c.st.x, hit.s, 1e-15);
        EXPECT_NEAR(c.st.y, hit.t, 1e-15);
      }
  EXPECT_EQ(equirectSizeForCubeFace(512), glm::uvec2(2048, 1024));
  // Capped by kMaxTextureTexels: the largest 2h × h within 8192² texels.
  const glm::uvec2 capped = equirectSizeForCubeFace(4096);
  EXPECT_EQ(capped.x, 2 * capped.y);
  EXPECT_LE(std::uint64_t(capped.x) * capped.y, kMaxTextureTexels);
  EXPECT_GT(std::uint64_t(capped.x + 2) * (capped.y + 1), kMaxTextureTexels);
}

TEST(CubeEnvironment, BadFacesNameTheField) {
  const fs::path dir = outputDir("errors");
  for (const char *k : kFaceKeys) writeSolidFace(dir / (std::string(k) + ".png"), 8, 8, {9, 9, 9});
  writeSolidFace(dir / "small.png", 4, 4, {9, 9, 9});
  writeSolidFace(dir / "wide.png", 8, 4, {9, 9, 9});
  const std::string allSix =
      R"("px": "px.png", "nx": "nx.png", "py": "py.png", "ny": "ny.png", "pz": "pz.png")";
  const std::pair<std::string, std::string> cases[] = {
      {R"({"environment": {"type": "cube"}})", "environment.faces: missing"},
      {R"({"environment": {"type": "cube", "faces": {)" + allSix + "}}}",
       "environment.faces.nz: missing"},
      {R"({"environment": {"type": "cube", "faces": {)" + allSix + R"(, "nz": "small.png"}}})",
       "environment.faces.nz: " + (dir / "small.png").string() +
           " is 4x4, but faces.px is 8x8; the six faces must be the same size"},
      {R"({"environment": {"type": "cube", "faces": {)" + allSix + R"(, "nz": "wide.png"}}})",
       "environment.faces.nz: " + (dir / "wide.png").string() +
           " is 8x4; a cube face must be square"},
      {R"({"environment": {"type": "cube", "faces": {)" + allSix + R"(, "nz": "gone.png"}}})",
       "environment.faces.nz: " + (dir / "gone.png").string() + ": cannot open"},
      {R"({"environment": {"type": "cube", "faces": {)" + allSix +
           R"(, "nz": "nz.png", "up": "x.png"}}})",
       "environment.faces.up: unknown field"},
      {R"({"environment": {"type": "cube", "image": "sky.hdr"}})",
       "environment.image: does not apply to a cube environment"},
      {R"({"environment": {"type": "image", "faces": {}}})",
       "environment.faces: does not apply to an image environment"},
      {R"({"environment": {"type": "cubemap"}})",
       "environment.type: must be \"sky\", \"image\" or \"cube\""}};
  for (const auto &[text, expected] : cases) {
    Result<Scene> s = loadCube(dir, text);
    ASSERT_FALSE(s.ok()) << text;
    const std::string &message = s.error().message;
    EXPECT_NE(message.find((dir / "scene.json").string() + ": " + expected), std::string::npos)
        << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(CubeEnvironment, SceneWriterWritesTheFacesBack) {
  const fs::path dir = outputDir("writer");
  fs::create_directories(dir / "sky");
  for (int k = 0; k < 6; ++k)
    writeSolidFace(dir / "sky" / (std::string(kFaceKeys[k]) + ".png"), 4, 4,
                   {std::uint8_t(40 * k), 100, 7});
  std::string faces;
  for (const char *k : kFaceKeys)
    faces += fmt::format("{}\"{}\": \"sky/{}.png\"", faces.empty() ? "" : ", ", k, k);
  Result<Scene> s = loadCube(
      dir, fmt::format(R"({{"environment": {{"type": "cube", "faces": {{{}}}, "intensity": 0.5, )"
                       R"("colorspace": "linear"}}}})",
                       faces));
  ASSERT_TRUE(s.ok()) << s.error().message;
  Result<std::string> text = sceneToJson(*s, dir / "out.json");
  ASSERT_TRUE(text.ok()) << text.error().message;
  const nlohmann::json written = nlohmann::json::parse(*text);
  const nlohmann::json &env = written.at("environment");
  EXPECT_EQ(env.at("type"), "cube");
  for (const char *k : kFaceKeys) EXPECT_EQ(env.at("faces").at(k), fmt::format("sky/{}.png", k));
  EXPECT_EQ(env.at("colorspace"), "linear");
  EXPECT_EQ(env.at("intensity"), 0.5);
  EXPECT_FALSE(env.contains("image"));
  Result<Scene> back = parseScene(*text, dir / "out.json");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->environment.type, s->environment.type);
  EXPECT_EQ(back->environment.intensity, s->environment.intensity);
  const TextureImage &a = s->images.at(s->environment.image);
  const TextureImage &b = back->images.at(back->environment.image);
  EXPECT_EQ(a.source, b.source);
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.floats, b.floats);
}

} // namespace
} // namespace sl
