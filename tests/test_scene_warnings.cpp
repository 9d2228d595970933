// The warnings a valid scene earns (scene/scene_warnings.h): reflect and refract without an
// environment, and coarse planes receiving shadows under flat or Gouraud shading, each once,
// naming what it is about; and none at all for the scenes shipped in data/scenes.
#include "scene/scene_warnings.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "io/scene_loader.h"

namespace sl {
namespace {

Scene parsed(const std::string &text) {
  Result<Scene> r = parseScene(text, "w.json");
  EXPECT_TRUE(r.ok()) << r.error().message;
  return r.ok() ? std::move(*r) : Scene{};
}

// Two spheres of a reflective material, one of a plain one, and an unused refractive one.
std::string reflectiveScene(const std::string &environment) {
  return R"({)" + environment + R"(
    "materials": {"chrome": {"reflect": 0.6}, "clay": {}, "glass": {"refract": {"ior": 1.5}}},
    "objects": [{"mesh": {"type": "sphere"}, "material": "chrome"},
                {"mesh": {"type": "sphere"}, "material": "chrome", "position": [2, 0, 0]},
                {"mesh": {"type": "sphere"}, "material": "clay", "position": [4, 0, 0]}]})";
}

TEST(SceneWarnings, ReflectWithoutEnvironmentWarnsOnceNamingTheMaterial) {
  const std::vector<std::string> w = sceneWarnings(parsed(reflectiveScene("")));
  ASSERT_EQ(w.size(), 1u); // chrome once for its two objects; glass is used by none
  EXPECT_EQ(w[0], "w.json: material 'chrome': reflect ignored: the scene has no environment to "
                  "reflect or refract (add one: docs/scene-format.md, environment)");
  for (ShadingMethod m : kAllShadingMethods)
    EXPECT_EQ(sceneWarnings(parsed(reflectiveScene("")), m), w) << toString(m);
}

TEST(SceneWarnings, ReflectWithEnvironmentDoesNotWarn) {
  EXPECT_TRUE(sceneWarnings(parsed(reflectiveScene(R"("environment": {"type": "sky"},)"))).empty());
}

TEST(SceneWarnings, RefractWithoutEnvironmentNamesRefract) {
  Scene s = parsed(reflectiveScene(""));
  for (std::uint32_t m = 0; m < s.materials.size(); ++m)
    if (s.materials[m].name == "glass") s.objects[2].material = m;
  const std::vector<std::string> w = sceneWarnings(s);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NE(w[1].find("material 'glass': refract ignored"), std::string::npos) << w[1];
}

// A box on a floor plane of `subdivisions`, under a directional light whose shadows are `shadows`.
std::string receiverScene(const std::string &subdivisions, bool shadows = true,
                          const std::string &floorShading = "") {
  return R"({"output": {"shading": "phong"},
    "lights": [{"type": "directional", "direction": [0, -1, 0.3], "diffuse": [1, 1, 1],
                "shadows": )" +
         std::string(shadows ? "true" : "false") + R"(}],
    "objects": [{"name": "floor", "mesh": {"type": "plane", "size": [4, 4])" +
         subdivisions + R"(})" + floorShading + R"(},
                {"name": "box", "mesh": {"type": "cube"}, "position": [0, 0.5, 0]}]})";
}

TEST(SceneWarnings, CoarseShadowReceiverWarnsUnderFlatAndGouraudNamingTheObject) {
  const Scene s = parsed(receiverScene(""));
  const std::string expected =
      "w.json: object 'floor': a plane of 1×1 quads (2 triangles) receives shadows, which flat "
      "and Gouraud shading test only per triangle or at its vertices: they vanish or split along "
      "its diagonals; give its mesh \"subdivisions\": [32, 32] (docs/shadows.md)";
  for (ShadingMethod m : {ShadingMethod::Flat, ShadingMethod::Gouraud})
    EXPECT_EQ(sceneWarnings(s, m), std::vector<std::string>{expected}) << toString(m);
  EXPECT_TRUE(sceneWarnings(s, ShadingMethod::Phong).empty());
  EXPECT_TRUE(sceneWarnings(s).empty()); // the output's method, Phong
}

TEST(SceneWarnings, CoarseReceiverFollowsTheObjectsOwnMethod) {
  const Scene own = parsed(receiverScene("", true, R"(, "shading": "gouraud")"));
  EXPECT_EQ(sceneWarnings(own).size(), 1u);
  EXPECT_TRUE(sceneWarnings(own, ShadingMethod::Phong).empty()); // --shading overrides it
}

TEST(SceneWarnings, SubdividedOrUnshadowedReceiverDoesNotWarn) {
  const std::string n = std::to_string(kMinShadowReceiverSubdivisions);
  const std::string below = std::to_string(kMinShadowReceiverSubdivisions - 1);
  for (ShadingMethod m : kAllShadingMethods) {
    SCOPED_TRACE(toString(m));
    EXPECT_TRUE(sceneWarnings(parsed(receiverScene(R"(, "subdivisions": [32, 32])")), m).empty());
    EXPECT_TRUE(
        sceneWarnings(parsed(receiverScene(", \"subdivisions\": [" + n + ", " + n + "]")), m)
            .empty());
    EXPECT_TRUE(sceneWarnings(parsed(receiverScene("", false)), m).empty());
  }
  // One side below the threshold is enough to lose a shadow along it.
  const Scene thin = parsed(receiverScene(", \"subdivisions\": [32, " + below + "]"));
  ASSERT_EQ(sceneWarnings(thin, ShadingMethod::Gouraud).size(), 1u);
  EXPECT_NE(sceneWarnings(thin, ShadingMethod::Gouraud)[0].find("32×" + below + " quads"),
            std::string::npos);
}

// Every scene shipped under data/scenes, under every method: loading prints nothing and the scene
// earns no warning.
TEST(SceneWarnings, ShippedScenesEarnNone) {
  const std::filesystem::path dir = std::filesystem::path(SHADELAB_SOURCE_DIR) / "data/scenes";
  std::size_t scenes = 0;
  for (const auto &entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().string());
    ::testing::internal::CaptureStderr();
    Result<Scene> s = loadSceneFile(entry.path());
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
    ASSERT_TRUE(s.ok()) << s.error().message;
    for (ShadingMethod m : kAllShadingMethods) {
      const std::vector<std::string> w = sceneWarnings(*s, m);
      EXPECT_TRUE(w.empty()) << toString(m) << ": " << w.front();
    }
    ++scenes;
  }
  EXPECT_GE(scenes, 20u);
}

} // namespace
} // namespace sl
