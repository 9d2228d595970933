// Only what a scene uses, as a matrix: for each scene of a feature set (plain Phong, a flat
// object, an environment with a mirror, shadows from a directional and a point light, MSAA), the
// passes a frame records (framePasses, what `render --explain` prints) and the pipeline variants
// the renderer creates are exactly the expected ones: nothing for an absent feature.
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gpu_fixture.h"
#include "render/features.h"

namespace sl::test {
namespace {

const std::string kMain = "main (graphics)";
const std::string kReadback = "readback (colour to host memory)";
const std::string kFlat = "flat-faces (compute: the model once per triangle of the flat objects)";
const std::string kSky = "sky (a draw at the end of main: the environment where no object is)";

// A sphere on a plane, an ambient and a directional light, Phong; each case changes one thing.
Scene baseScene() {
  Scene s;
  s.output.width = s.output.height = 48;
  s.camera.position = {0.0f, 1.5f, 4.0f};
  s.materials.resize(2);
  Object plane;
  plane.mesh.type = MeshType::Plane;
  plane.mesh.planeSize = {4.0f, 4.0f};
  plane.transform.position = {0.0f, -1.0f, 0.0f};
  Object sphere;
  sphere.mesh.type = MeshType::Sphere;
  sphere.mesh.segments = 16;
  sphere.mesh.rings = 8;
  sphere.material = 1;
  s.objects = {plane, sphere};
  Light ambient;
  ambient.type = LightType::Ambient;
  ambient.ambient = glm::vec3(0.1f);
  Light sun;
  sun.type = LightType::Directional;
  sun.direction = glm::normalize(glm::vec3(-1.0f, -2.0f, -1.0f));
  sun.diffuse = glm::vec3(0.8f);
  s.lights = {ambient, sun};
  return s;
}

struct MatrixCase {
  const char *name;
  void (*change)(Scene &);
  std::vector<std::string> passes;
  std::set<std::string> pipelines;
};

class FeatureMatrix : public GpuTest, public ::testing::WithParamInterface<MatrixCase> {};

TEST_P(FeatureMatrix, ExactlyTheExpectedPassesAndVariants) {
  const MatrixCase &c = GetParam();
  Scene s = baseScene();
  c.change(s);
  EXPECT_EQ(framePasses(deriveFeatures(s)), c.passes);
  // As `render` does: a target with the scene's sample count.
  useScene(session, s);
  useTarget(session, {s.output.width, s.output.height}, ColorFormat::Float32, s.output.samples);
  renderFrame(renderer, session.scene, s, session.target);
  std::set<std::string> created;
  for (const PipelineCreation &p : renderer.creations) created.insert(p.name);
  EXPECT_EQ(created, c.pipelines);
}

const std::string kPhong = "phong a1 d1 p0 s0 phong alpha32";

INSTANTIATE_TEST_SUITE_P(
    Scenes, FeatureMatrix,
    ::testing::Values(
        MatrixCase{"phong", [](Scene &) {}, {kMain, kReadback}, {kPhong}},
        MatrixCase{
            "one_flat_object",
            [](Scene &s) { s.objects[1].shading = ShadingMethod::Flat; },
            {kFlat, kMain, kReadback},
            {kPhong, "flat a1 d1 p0 s0 phong alpha32", "flat-faces a1 d1 p0 s0 phong alpha32"}},
        MatrixCase{"environment_mirror",
                   [](Scene &s) {
                     s.environment.enabled = true;
                     s.materials[1].reflect = 1.0f;
                   },
                   {kMain, kSky, kReadback},
                   {kPhong, kPhong + " environment", "sky a0 d0 p0 s0 phong"}},
        MatrixCase{
            "directional_shadows",
            [](Scene &s) { s.lights[1].shadows.enabled = true; },
            {"shadow (depth only: 1 view(s) of 1024×1024, every object in each)", kMain, kReadback},
            {"shadow (depth only)", kPhong + " shadows"}},
        MatrixCase{
            "point_light_cube_shadows",
            [](Scene &s) {
              Light point;
              point.type = LightType::Point;
              point.position = {1.0f, 2.0f, 1.0f};
              point.diffuse = glm::vec3(0.5f);
              point.shadows = {.enabled = true, .resolution = 256};
              s.lights.push_back(point);
            },
            {"shadow (depth only: 6 view(s) of 256×256, every object in each)", kMain, kReadback},
            {"shadow (depth only)", "phong a1 d1 p1 s0 phong alpha32 shadows"}},
        // An integer α is compiled in (alpha32 above); any other α is raised with pow at run
        // time, in a variant without it.
        MatrixCase{"fractional_shininess",
                   [](Scene &s) {
                     for (Material &m : s.materials) m.shininess = 32.5f;
                   },
                   {kMain, kReadback},
                   {"phong a1 d1 p0 s0 phong"}},
        MatrixCase{"msaa4",
                   [](Scene &s) { s.output.samples = 4; },
                   {"main (graphics, 4 samples, resolved at the end)", kReadback},
                   {kPhong + " msaa4"}}),
    [](const auto &info) { return std::string(info.param.name); });

} // namespace
} // namespace sl::test
