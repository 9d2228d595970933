// `shadelab check` on every scene the project ships (data/scenes, recursively), at its own size
// and with the options the command uses: what a user runs first must pass (issue 16: shadows.json
// failed under every pipeline, box_on_plane.json under Gouraud). A scene added to data/scenes is
// covered without touching this file. Also the checker's sky: a scene lit only by an ambient
// light under a bright sky failed the bound at every sky pixel. A scene whose shadows the
// reference cannot trace (a glTF model under a shadowing light: data/scenes/showcase) is checked
// as shipped and compared with its shadows off.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "check/check_report.h"
#include "check/checker.h"
#include "io/scene_loader.h"
#include "gpu_fixture.h"

namespace sl::test {
namespace {

std::vector<std::string> shippedScenes() {
  std::vector<std::string> files;
  const std::filesystem::path root = std::filesystem::path(SHADELAB_SOURCE_DIR) / "data/scenes";
  for (const auto &entry : std::filesystem::recursive_directory_iterator(root))
    if (entry.is_regular_file() && entry.path().extension() == ".json")
      files.push_back(std::filesystem::relative(entry.path(), root).string());
  std::sort(files.begin(), files.end());
  return files;
}

class CheckShipped : public GpuTest, public ::testing::WithParamInterface<std::string> {};

// Whether the CPU reference cannot trace the scene's shadows: a light casts them and an object is
// a mesh from a file (the showcase's glTF model under its sun), which its shadow rays cannot
// intersect (raster_reference.h, shadowsTraced).
bool shadowsUntraced(const Scene &scene) {
  const bool fromFile =
      std::any_of(scene.objects.begin(), scene.objects.end(),
                  [](const Object &o) { return o.mesh.type == MeshType::Triangles; });
  const bool shadowed = std::any_of(scene.lights.begin(), scene.lights.end(),
                                    [](const Light &l) { return l.shadows.enabled; });
  return fromFile && shadowed;
}

Scene withoutShadows(Scene scene) {
  for (Light &l : scene.lights) l.shadows.enabled = false;
  return scene;
}

TEST_P(CheckShipped, PassesUnderEveryPipeline) {
  const std::string path = std::string(SHADELAB_SOURCE_DIR) + "/data/scenes/" + GetParam();
  Result<Scene> scene = loadSceneFile(path);
  ASSERT_TRUE(scene) << scene.error().message;
  const CheckOptions options = defaultCheckOptions(*scene);
  const CheckResult result = checkScene(session, *scene, options);
  ASSERT_EQ(result.methods.size(), 3u);
  const bool untraced = shadowsUntraced(*scene);
  for (const MethodCheck &m : result.methods) {
    EXPECT_TRUE(m.passed()) << GetParam() << " " << describe(m, options);
    // Such a scene passes the value checks and the bound as shipped, uncompared; the reference
    // then compares everything but the shadows, below.
    EXPECT_EQ(m.compared, !untraced) << GetParam() << " " << describe(m, options);
    if (untraced) continue;
    // The masks leave most of the image compared: a check that compares nothing passes
    // anything.
    EXPECT_GT(m.comparedPixels, m.scan.covered / 2) << GetParam() << " " << describe(m, options);
  }
  if (!untraced) return;
  const CheckResult unshadowed = checkScene(session, withoutShadows(*scene), options);
  ASSERT_EQ(unshadowed.methods.size(), 3u);
  for (const MethodCheck &m : unshadowed.methods) {
    const std::string what = GetParam() + " without shadows: " + describe(m, options);
    EXPECT_TRUE(m.passed()) << what;
    EXPECT_TRUE(m.compared) << what;
    EXPECT_GT(m.comparedPixels, m.scan.covered / 2) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(DataScenes, CheckShipped, ::testing::ValuesIn(shippedScenes()),
                         [](const ::testing::TestParamInfo<std::string> &info) {
                           std::string name = info.param;
                           for (char &c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

using CheckSky = GpuTest;

// Lit by an ambient light only (the sphere is 0.14 at most), under a sky up to 0.9 bright: every
// sky pixel and the reflecting sphere's are over ka·Ia, and the bound must include the sky.
TEST_F(CheckSky, AnAmbientOnlySceneUnderABrightSkyPasses) {
  Scene s;
  s.camera.position = {0.0f, 0.5f, 4.0f};
  s.output.width = 96;
  s.output.height = 64;
  s.environment.enabled = true;
  s.environment.zenith = {0.2f, 0.4f, 0.9f};
  s.environment.horizon = {0.9f, 0.9f, 0.85f};
  Light ambient;
  ambient.type = LightType::Ambient;
  ambient.ambient = glm::vec3(0.2f);
  s.lights = {ambient};
  Material clay, chrome;
  clay.ambient = {0.7f, 0.5f, 0.4f};
  chrome.ambient = glm::vec3(0.1f);
  chrome.reflect = 0.9f;
  s.materials = {clay, chrome};
  Object a, b;
  a.transform.position = {-1.1f, 0.0f, 0.0f};
  b.material = 1;
  b.transform.position = {1.1f, 0.0f, 0.0f};
  s.objects = {a, b};
  const CheckOptions options = defaultCheckOptions(s);
  const CheckResult result = checkScene(session, s, options);
  for (const MethodCheck &m : result.methods) {
    EXPECT_TRUE(m.passed()) << describe(m, options);
    EXPECT_GT(m.maxValue, 0.85f) << "the sky is not in the image: the test shows nothing";
    EXPECT_LE(m.maxValue, 0.9f);
  }
}

} // namespace
} // namespace sl::test
