#pragma once
// Shared by the hard-case tests (test_hard_*.cpp, docs/robustness.md): the scenes of tests/hard/
// and their settings, results by pipeline, failure images, the ray through a pixel.
#include <cctype>
#include <string>

#include "check/check_report.h"
#include "check/checker.h"
#include "gpu_fixture.h"
#include "io/scene_loader.h"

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
  for (const MethodCheck &m : r.methods)
    s += "\n  " + describe(m, o) + "\n    " + describeDetails(m, o);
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

// A test-name-safe version of a file name: every character but letters and digits becomes '_'.
inline std::string testName(std::string s) {
  for (char &ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
}

} // namespace sl::test
