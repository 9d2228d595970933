#include <gtest/gtest.h>
#include "check/checker.h"
#include "gpu_fixture.h"
#include "scene/scene_loader.h"
namespace sl::test {
namespace {
std::string hardPath(const std::string &f) { return std::string(SHADELAB_SOURCE_DIR) + "/tests/hard/" + f; }
TEST_F(GpuTest, DISABLED_Probe) {
  for (const HardCase &c : hardCases()) {
    Result<Scene> s = loadSceneFile(hardPath(c.file));
    ASSERT_TRUE(s.ok()) << s.error().message;
    for (std::uint32_t naive : {0u, 1u, 2u, 4u}) {
      CheckOptions o = c.options; o.naive = naive;
      CheckResult r = checkScene(renderer, *s, o);
      for (auto &m : r.methods) std::printf("%s naive%u %s\n", c.file.c_str(), naive, describe(m, o).c_str());
    }
  }
}
TEST_F(GpuTest, Dbg) {
  Result<Scene> s = loadSceneFile(hardPath("hdr.json"));
  CheckOptions o = findHardCase("hdr.json")->options; o.keepImages = true; o.methods = {ShadingMethod::Phong};
  CheckResult r = checkScene(renderer, *s, o);
  auto &m = r.methods[0];
  for (int y = 47; y < 56; ++y) { for (int x = 27; x < 36; ++x) std::printf("%8.2f/%8.2f ", m.gpu.at(x,y).r, m.reference.at(x,y).r); std::printf("\n"); }
  // try each light alone
  for (int k = 0; k < 3; ++k) {
    Scene t = *s; t.lights = {s->lights[k]};
    CheckResult q = checkScene(renderer, t, o);
    std::printf("light %d: %s\n", k, describe(q.methods[0], o).c_str());
  }
}
TEST_F(GpuTest, Dbg2) {
  for (float alpha : {1e4f, 1e6f, 1e10f, 1e30f, 3.4e38f}) {
  Scene s;
  s.output.width = s.output.height = 33;
  s.camera.position = {0, 2, 0}; s.camera.up = {0, 0, -1};
  Material m; m.ambient = glm::vec3(0); m.diffuse = glm::vec3(0); m.specular = glm::vec3(1); m.shininess = alpha;
  s.materials = {m};
  Object o; o.mesh.type = MeshType::Plane; o.mesh.planeSize = {4, 4};
  s.objects = {o};
  Light l; l.type = LightType::Directional; l.direction = {0, -1, 0}; l.specular = glm::vec3(1); l.diffuse = glm::vec3(0);
  s.lights = {l};
  for (ShadingMethod sm : {ShadingMethod::Phong}) {
    CheckOptions co; co.methods = {sm}; co.keepImages = true;
    CheckResult r = checkScene(renderer, s, co);
    std::printf("alpha %g: %s\n  centre gpu %g ref %g\n", alpha, describe(r.methods[0], co).c_str(), r.methods[0].gpu.at(16,16).r, r.methods[0].reference.at(16,16).r);
  }
  }
}
}}
