#pragma once
// Shared by the hard-case tests (test_hard_*.cpp, docs/robustness.md): the scenes of tests/hard/
// and their settings, results by pipeline, failure images, the ray through a pixel.
#include <cctype>
#include <string>

#include "check/checker.h"
#include "gpu_fixture.h"
#include "io/scene_loader.h"
#include "scene/transform.h"

namespace sl::test {

inline std::string hardScenePath(const std::string &file) {
  return std::string(SHADELAB_SOURCE_DIR) + "/tests/hard/" + file;
}

inline Scene loadHardScene(const std::string &file) {
  Result<Scene> scene = loadSceneFile(hardScenePath(file));
  EXPECT_TRUE(scene.ok()) << scene.error().message;
  return scene.ok() ? std::move(*scene) : Scene{};
}

inline const HardCase &hardCase(const std::string &file) {
  const HardCase *c = findHardCase(file);
  EXPECT_NE(c, nullptr) << file << " is not in hardCases()";
  static const HardCase none{};
  return c ? *c : none;
}

inline std::string describeAll(const CheckResult &r, const CheckOptions &o) {
  std::string s;
  for (const MethodCheck &m : r.methods) s += "\n  " + describe(m, o);
  return s;
}

inline void writeFailureImages(const std::string &name, const CheckResult &r) {
  for (const MethodCheck &m : r.methods)
    if (!m.passed() && m.compared)
      writeDiffImages(name + "_" + toString(m.method), m.gpu, m.reference);
}

inline const MethodCheck &methodResult(const CheckResult &r, ShadingMethod method) {
  for (const MethodCheck &m : r.methods)
    if (m.method == method) return m;
  ADD_FAILURE() << "no result for " << toString(method);
  static const MethodCheck none{};
  return none;
}

// The world-space ray through the centre of pixel (x, y), from the near plane.
struct Ray {
  glm::dvec3 origin, direction;
};

inline Ray pixelRay(const Scene &s, int x, int y) {
  const glm::dmat4 inv = glm::inverse(glm::dmat4(
      projectionMatrix(s.camera, float(s.output.width) / s.output.height) * viewMatrix(s.camera)));
  const double ndcX = (x + 0.5) / s.output.width * 2.0 - 1.0;
  const double ndcY = (y + 0.5) / s.output.height * 2.0 - 1.0;
  const glm::dvec4 n = inv * glm::dvec4(ndcX, ndcY, 0.0, 1.0),
                   f = inv * glm::dvec4(ndcX, ndcY, 1.0, 1.0);
  const glm::dvec3 a = glm::dvec3(n) / n.w, b = glm::dvec3(f) / f.w;
  return {a, glm::normalize(b - a)};
}

// A test-name-safe version of a file name: every character but letters and digits becomes '_'.
inline std::string testName(std::string s) {
  for (char &ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
}

} // namespace sl::test
