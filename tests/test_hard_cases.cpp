// The numerical hard-case suite (docs/robustness.md, ../shared/HARDCASES.md): every scene of
// tests/hard/ through the checker (engine/check/checker.h) with the guarded pipelines, the
// negative controls that must fail, the cases that need more than a file (custom meshes, a
// cutoff sweep, analytic and symmetry checks), the NaN/Inf detector's self-test, load-time
// errors, randomised valid scenes and the `shadelab check` command. GPU tests run on the default
// device (lavapipe in CI) with the validation layer on; any message fails the test.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sys/wait.h>

#include "check/checker.h"
#include "gpu_fixture.h"
#include "scene/primitives.h"
#include "io/scene_loader.h"
#include "scene/transform.h"
#include "shading/lighting.h"
#include "shading/pack.h"

#include "run_command.h"

namespace sl::test {
namespace {

std::string hardScenePath(const std::string &file) {
  return std::string(SHADELAB_SOURCE_DIR) + "/tests/hard/" + file;
}

Scene loadHardScene(const std::string &file) {
  Result<Scene> scene = loadSceneFile(hardScenePath(file));
  EXPECT_TRUE(scene.ok()) << scene.error().message;
  return scene.ok() ? std::move(*scene) : Scene{};
}

const HardCase &hardCase(const std::string &file) {
  const HardCase *c = findHardCase(file);
  EXPECT_NE(c, nullptr) << file << " is not in hardCases()";
  static const HardCase none{};
  return c ? *c : none;
}

std::string describeAll(const CheckResult &r, const CheckOptions &o) {
  std::string s;
  for (const MethodCheck &m : r.methods) s += "\n  " + describe(m, o);
  return s;
}

void writeFailureImages(const std::string &name, const CheckResult &r) {
  for (const MethodCheck &m : r.methods)
    if (!m.passed() && m.compared)
      writeDiffImages(name + "_" + toString(m.method), m.gpu, m.reference);
}

const MethodCheck &methodResult(const CheckResult &r, ShadingMethod method) {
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

Ray pixelRay(const Scene &s, int x, int y) {
  const glm::dmat4 inv = glm::inverse(glm::dmat4(
      projectionMatrix(s.camera, float(s.output.width) / s.output.height) * viewMatrix(s.camera)));
  const double ndcX = (x + 0.5) / s.output.width * 2.0 - 1.0;
  const double ndcY = (y + 0.5) / s.output.height * 2.0 - 1.0;
  const glm::dvec4 n = inv * glm::dvec4(ndcX, ndcY, 0.0, 1.0),
                   f = inv * glm::dvec4(ndcX, ndcY, 1.0, 1.0);
  const glm::dvec3 a = glm::dvec3(n) / n.w, b = glm::dvec3(f) / f.w;
  return {a, glm::normalize(b - a)};
}

// --- every case passes with the guarded pipelines ------------------------------------------------

class HardCaseFile : public GpuTest, public ::testing::WithParamInterface<std::string> {};

TEST_P(HardCaseFile, PassesWithGuardedPipelines) {
  const HardCase &c = hardCase(GetParam());
  CheckOptions o = c.options;
  o.keepImages = true;
  const CheckResult r = checkScene(renderer, loadHardScene(c.file), o);
  ASSERT_EQ(r.methods.size(), o.methods.size());
  const bool lavapipe = context.chosen.name.find("llvmpipe") != std::string::npos;
  for (const MethodCheck &m : r.methods) {
    EXPECT_GT(m.scan.covered, 0u) << toString(m.method);
    if (!c.knownToFail(m.method)) {
      EXPECT_TRUE(m.passed()) << c.file << " (" << c.probes << "):\n  " << describe(m, o);
    } else if (lavapipe) {
      EXPECT_FALSE(m.passed()) << c.file << ": the known issue (" << c.knownIssue
                               << ") no longer reproduces; remove it from hardCases()";
    } else {
      std::printf("%s: %s (known issue on lavapipe: %s)\n", c.file.c_str(), describe(m, o).c_str(),
                  c.knownIssue.c_str());
    }
  }
  if (!r.passed()) writeFailureImages(currentTestName(), r);
}

// The known issue is exactly what the case says: negative values, nothing else.
TEST_F(GpuTest, GouraudSteepInterpolationFailsOnlyByNegatives) {
  const HardCase &c = hardCase("gouraud_steep_interpolation.json");
  const CheckResult r = checkScene(renderer, loadHardScene(c.file), c.options);
  const MethodCheck &m = methodResult(r, ShadingMethod::Gouraud);
  EXPECT_EQ(m.scan.nan + m.scan.inf + m.aboveBound + m.aboveTolerance, 0u)
      << describe(m, c.options);
  if (!m.passed()) {
    EXPECT_EQ(m.failures.size(), 1u) << describe(m, c.options);
    EXPECT_GT(m.scan.negative, 0u);
    // The error is small against the triangle's range (1.5e9) but flips the sign.
    EXPECT_GT(m.scan.mostNegative, -1e6f);
  }
}

std::vector<std::string> hardCaseFiles() {
  std::vector<std::string> files;
  for (const HardCase &c : hardCases()) files.push_back(c.file);
  return files;
}

std::string testName(std::string s) {
  for (char &ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
}

INSTANTIATE_TEST_SUITE_P(Cases, HardCaseFile, ::testing::ValuesIn(hardCaseFiles()),
                         [](const auto &info) { return testName(info.param); });

TEST(HardCaseTable, EveryFileHasSettingsAndEverySettingAFile) {
  std::size_t files = 0;
  for (const auto &entry : std::filesystem::directory_iterator(hardScenePath(""))) {
    if (entry.path().extension() != ".json") continue;
    ++files;
    EXPECT_NE(findHardCase(entry.path().filename().string()), nullptr) << entry.path();
  }
  EXPECT_EQ(files, hardCases().size());
  for (const HardCase &c : hardCases()) {
    EXPECT_TRUE(std::filesystem::exists(hardScenePath(c.file))) << c.file;
    std::ifstream in(hardScenePath(c.file));
    std::string first;
    std::getline(in, first);
    EXPECT_EQ(first.rfind("// ", 0), 0u) << c.file << ": must start with a // comment";
  }
}

// --- negative controls: a deliberately unguarded variant must fail -------------------------------

struct NegativeControlCase {
  std::string file;
  std::uint32_t naive;
};

class NegativeControl : public GpuTest,
                        public ::testing::WithParamInterface<NegativeControlCase> {};

TEST_P(NegativeControl, NaiveVariantFails) {
  const HardCase &c = hardCase(GetParam().file);
  CheckOptions o = c.options;
  o.naive = GetParam().naive;
  const CheckResult r = checkScene(renderer, loadHardScene(c.file), o);
  EXPECT_FALSE(r.passed()) << c.file << " with naive bits " << o.naive
                           << " passed: the check cannot fail" << describeAll(r, o);
  std::printf("negative control %s naive %u:%s\n", c.file.c_str(), o.naive,
              describeAll(r, o).c_str());
}

std::vector<NegativeControlCase> negativeControlCases() {
  std::vector<NegativeControlCase> cases;
  for (const HardCase &c : hardCases())
    for (std::uint32_t bit : {gpu::kNaiveUnguardedPow, gpu::kNaiveNoRenormalize,
                              gpu::kNaiveNoDistanceClamp, gpu::kNaiveHalfRangeAngle})
      if (c.catches & bit) cases.push_back({c.file, bit});
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Cases, NegativeControl, ::testing::ValuesIn(negativeControlCases()),
                         [](const auto &info) {
                           return testName(info.param.file) + "_naive" +
                                  std::to_string(info.param.naive);
                         });

TEST_F(GpuTest, NegativeControlsFailForTheReasonTheyGuard) {
  // pow of a negative base: NaN (lavapipe: pow(x < 0, y) is NaN for a uniform y, even 2 and 32).
  {
    const HardCase &c = hardCase("negative_pow_base.json");
    CheckOptions o = c.options;
    o.naive = gpu::kNaiveUnguardedPow;
    const CheckResult r = checkScene(renderer, loadHardScene(c.file), o);
    for (const MethodCheck &m : r.methods)
      EXPECT_TRUE(m.scan.nan > 0 || m.aboveTolerance > 0) << describe(m, o);
  }
  // No renormalisation: the highlight on the coarse sphere is far too dim (Phong only).
  {
    const HardCase &c = hardCase("renormalisation.json");
    CheckOptions o = c.options;
    o.naive = gpu::kNaiveNoRenormalize;
    const MethodCheck m =
        methodResult(checkScene(renderer, loadHardScene(c.file), o), ShadingMethod::Phong);
    EXPECT_GT(m.maxError, 0.3f) << describe(m, o);
    EXPECT_GT(m.aboveTolerance, m.comparedPixels / 10) << describe(m, o);
  }
  // No distance clamp: f = 1/d² ≈ 1e12 at the pixel 1e-6 below light A: over the bound.
  {
    const HardCase &c = hardCase("light_on_surface.json");
    CheckOptions o = c.options;
    o.naive = gpu::kNaiveNoDistanceClamp;
    const MethodCheck m =
        methodResult(checkScene(renderer, loadHardScene(c.file), o), ShadingMethod::Phong);
    EXPECT_TRUE(m.aboveBound > 0 || m.scan.inf > 0 || m.scan.nan > 0) << describe(m, o);
    EXPECT_GT(m.maxValue, 1e10f) << describe(m, o);
  }
}

// --- negative pow base: lavapipe's choices and the uniform α = 2 ---------------------------------

// Which planes of negative_pow_base.json the naive variant turns to NaN, documented per device:
// on lavapipe every uniform α gives NaN for a negative base (HARDCASES: only a constant exponent
// 2 or 4 is rewritten to a multiply; shininess is always a push constant here).
TEST_F(GpuTest, NaivePowOfNegativeBaseIsNaNForEveryUniformAlpha) {
  Scene s = loadHardScene("negative_pow_base.json");
  CheckOptions o = hardCase("negative_pow_base.json").options;
  o.methods = {ShadingMethod::Phong};
  o.keepImages = true;
  o.naive = gpu::kNaiveUnguardedPow;
  const ImageF img = checkScene(renderer, s, o).methods[0].gpu;
  const ImageF ref =
      renderRasterReference(withSentinelBackground(s), {.shading = ShadingMethod::Phong});
  // Each plane fills a third of the image; the far half (top rows, z < -0.3) has r·o < 0.
  for (int plane = 0; plane < 3; ++plane) {
    std::size_t nan = 0, negativeBase = 0;
    for (std::uint32_t y = 0; y < img.height / 4; ++y)
      for (std::uint32_t x = plane * img.width / 3 + 4; x < (plane + 1) * img.width / 3 - 4; ++x) {
        if (!isCovered(ref.at(x, y))) continue;
        ++negativeBase;
        nan += isNaNBits(img.at(x, y).r);
      }
    const bool lavapipe = context.chosen.name.find("llvmpipe") != std::string::npos;
    std::printf("plane %s: %zu of %zu pixels with r·o < 0 are NaN under the naive pow (%s)\n",
                s.objects[plane].name.c_str(), nan, negativeBase, context.chosen.name.c_str());
    ASSERT_GT(negativeBase, 50u);
    if (lavapipe) {
      EXPECT_EQ(nan, negativeBase) << s.objects[plane].name;
    }
  }
  // The guarded pipelines give the reference's ambient + diffuse there (no specular; α = 2.0 as a
  // uniform agrees with the CPU's pow(x, 2.0f) everywhere: the case's reference comparison).
  o.naive = 0;
  const ImageF guarded = checkScene(renderer, s, o).methods[0].gpu;
  for (std::uint32_t y = 0; y < img.height / 4; ++y)
    for (std::uint32_t x = 0; x < img.width; ++x)
      if (isCovered(ref.at(x, y))) {
        ASSERT_NEAR(guarded.at(x, y).r, ref.at(x, y).r, 1e-6f) << x << "," << y;
      }
}

// --- zero and cancelling normals (custom meshes) -------------------------------------------------

// The cone with a (0, 0, 0) apex normal, and the plane as a welded double-sided sheet: front and
// back triangles share every vertex, and the averaged normal, which cancels, is stored as 0.
std::vector<Mesh> zeroNormalMeshes(const Scene &s) {
  Mesh cone = buildMesh(s.objects[0].mesh);
  for (std::uint32_t i = 0; i < s.objects[0].mesh.segments; ++i)
    cone.vertices[i].normal = glm::vec3(0);
  Mesh sheet = buildMesh(s.objects[1].mesh);
  const std::size_t n = sheet.indices.size();
  for (std::size_t t = 0; t < n; t += 3) {
    sheet.indices.push_back(sheet.indices[t]);
    sheet.indices.push_back(sheet.indices[t + 2]);
    sheet.indices.push_back(sheet.indices[t + 1]);
  }
  for (Vertex &v : sheet.vertices) v.normal = glm::vec3(0);
  return {cone, sheet};
}

TEST_F(GpuTest, ZeroNormalsUseTheDocumentedFallbacks) {
  const Scene s = loadHardScene("zero_normals.json");
  const std::vector<Mesh> meshes = zeroNormalMeshes(s);
  CheckOptions o = hardCase("zero_normals.json").options;
  o.meshes = &meshes;
  o.keepImages = true;
  const CheckResult r = checkScene(renderer, s, o);
  ASSERT_EQ(r.methods.size(), 3u);
  EXPECT_TRUE(r.passed()) << describeAll(r, o); // finite, non-negative, within the bound

  // Where the sheet is seen (away from its border): Phong takes the normal facing the eye, so
  // the value is the model with n = normalize(eye − p); Gouraud's zero vertex normals light
  // nothing, leaving ka·ΣIa.
  const Scene sentinel = withSentinelBackground(s);
  const glm::mat4 viewProj =
      projectionMatrix(s.camera, float(s.output.width) / s.output.height) * viewMatrix(s.camera);
  const auto frame = std::make_unique<gpu::GpuFrame>(packFrame(sentinel, viewProj));
  const gpu::GpuMaterial material = packMaterial(s.materials[s.objects[1].material]);
  const glm::vec3 ambientOnly =
      s.materials[s.objects[1].material].ambient * glm::vec3(frame->ambientSum);
  const glm::vec3 eye = s.camera.position;
  const ImageF &phong = methodResult(r, ShadingMethod::Phong).gpu;
  const ImageF &gouraud = methodResult(r, ShadingMethod::Gouraud).gpu;
  std::size_t checked = 0;
  float worstPhong = 0, worstGouraud = 0;
  for (int y = 0; y < int(s.output.height); ++y)
    for (int x = 0; x < int(s.output.width); ++x) {
      const Ray ray = pixelRay(s, x, y);
      const double t = -ray.origin.y / ray.direction.y;
      const glm::dvec3 p = ray.origin + t * ray.direction;
      const glm::dvec3 local = p - glm::dvec3(s.objects[1].transform.position);
      const double margin = 0.1;
      if (!(t > 0) || std::abs(local.x) > 0.8 - margin || std::abs(local.z) > 0.8 - margin)
        continue;
      ++checked;
      const glm::vec3 pf(p);
      const glm::vec3 expected =
          shading::shadeLights(material, pf, glm::normalize(eye - pf), eye, *frame);
      worstPhong = std::max(worstPhong, glm::length(glm::vec3(phong.at(x, y)) - expected));
      worstGouraud = std::max(worstGouraud, glm::length(glm::vec3(gouraud.at(x, y)) - ambientOnly));
    }
  EXPECT_GT(checked, 300u);
  EXPECT_LT(worstPhong, 2e-3f) << "Phong sheet does not face the eye";
  EXPECT_LT(worstGouraud, 1e-6f) << "Gouraud sheet is not ambient-only";
}

// --- spot cutoff sweep ---------------------------------------------------------------------------

TEST_F(GpuTest, SpotCutoffSweepIsMonotoneFiniteAndDocumented) {
  const Scene base = loadHardScene("spot_sweep.json");
  ASSERT_EQ(base.lights[1].type, LightType::Spot);
  CheckOptions o = hardCase("spot_sweep.json").options;
  o.keepImages = true;
  const std::vector<float> cutoffs = {0.0f, 0.01f, 45.0f, 89.9f, 90.0f, 120.0f, 180.0f};
  auto render = [&](float cutoff, float exponent, LightType type = LightType::Spot) {
    Scene s = base;
    s.lights[1].cutoffDegrees = cutoff;
    s.lights[1].exponent = exponent;
    s.lights[1].type = type;
    const CheckResult r = checkScene(renderer, s, o);
    EXPECT_TRUE(r.passed()) << "cutoff " << cutoff << " exponent " << exponent << describeAll(r, o);
    return r;
  };
  std::vector<CheckResult> sweep;
  for (float c : cutoffs) sweep.push_back(render(c, 0.0f));
  const CheckResult narrowFalloff = render(180.0f, 2.0f);
  const CheckResult point = render(180.0f, 0.0f, LightType::Point);

  const std::uint32_t w = base.output.width, h = base.output.height;
  for (std::size_t mi = 0; mi < o.methods.size(); ++mi) {
    SCOPED_TRACE(toString(o.methods[mi]));
    // Monotone: a wider cone never darkens a pixel (up to interpolation rounding).
    for (std::size_t k = 0; k + 1 < cutoffs.size(); ++k) {
      const ImageF &a = sweep[k].methods[mi].gpu, &b = sweep[k + 1].methods[mi].gpu;
      std::size_t darker = 0;
      for (std::size_t i = 0; i < a.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c)
          darker += b.pixels[i][c] < a.pixels[i][c] - 1e-6f * std::max(1.0f, a.pixels[i][c]);
      EXPECT_EQ(darker, 0u) << "cutoff " << cutoffs[k] << " -> " << cutoffs[k + 1];
    }
    // The ceiling is the upper half of the image (the camera looks level from between the two).
    const ImageF &unlit = sweep[0].methods[mi].gpu;
    auto ceilingLit = [&](const ImageF &img) {
      std::size_t lit = 0, total = 0;
      for (std::uint32_t y = 0; y < h / 2 - 2; ++y)
        for (std::uint32_t x = 0; x < w; ++x) {
          if (!isCovered(img.at(x, y))) continue;
          ++total;
          lit += img.at(x, y).r > unlit.at(x, y).r + 1e-3f;
        }
      return std::pair(lit, total);
    };
    // Cutoff 0 and 0.01° light (almost) nothing: cos(0.01°) rounds to 1.0f, the axis only.
    for (int k : {0, 1}) {
      std::size_t lit = 0;
      const ImageF &img = sweep[k].methods[mi].gpu;
      for (std::size_t i = 0; i < img.pixels.size(); ++i)
        lit += img.pixels[i].r > unlit.pixels[i].r + 1e-3f;
      EXPECT_LE(lit, 1u) << "cutoff " << cutoffs[k];
    }
    EXPECT_EQ(ceilingLit(sweep[4].methods[mi].gpu).first, 0u) << "90°: the ceiling must be unlit";
    const auto [lit120, total120] = ceilingLit(sweep[5].methods[mi].gpu);
    EXPECT_GT(lit120, total120 / 10) << "120°: the ceiling outside the 60° disc is lit";
    EXPECT_LT(lit120, total120) << "120°: the ceiling above the light is not";
    const auto [lit180, total180] = ceilingLit(sweep[6].methods[mi].gpu);
    EXPECT_EQ(lit180, total180) << "180°, exponent 0: the whole ceiling is lit";
    EXPECT_EQ(ceilingLit(narrowFalloff.methods[mi].gpu).first, 0u)
        << "exponent 2: cos^e is 0 beyond 90°, so the ceiling stays unlit";
    // Cutoff 180° with exponent 0 is a point light.
    const ImageF &spot180 = sweep[6].methods[mi].gpu, &pointImg = point.methods[mi].gpu;
    float worst = 0;
    for (std::size_t i = 0; i < spot180.pixels.size(); ++i)
      worst = std::max(worst, glm::length(glm::vec3(spot180.pixels[i] - pointImg.pixels[i])));
    EXPECT_LE(worst, 1e-5f) << "spot 180° vs point light";
  }
}

// --- non-uniform scale against the analytic ellipsoid --------------------------------------------

TEST_F(GpuTest, NonUniformScaleMatchesAnalyticEllipsoidNormals) {
  const Scene s = loadHardScene("nonuniform_scale.json");
  CheckOptions o = hardCase("nonuniform_scale.json").options;
  o.methods = {ShadingMethod::Phong};
  o.keepImages = true;
  const CheckResult r = checkScene(renderer, s, o);
  ASSERT_TRUE(r.passed()) << describeAll(r, o);
  const ImageF &img = r.methods[0].gpu;

  // The ellipsoid |S⁻¹·Rᵀ·(x − c)| = 1, R a rotation by θ about y, written out here rather than
  // through modelMatrix/normalMatrix so that the check does not share the renderer's transform
  // code. Its normal is the gradient R·S⁻²·Rᵀ·(x − c); the model matrix itself would give R·S·q.
  const Object &obj = s.objects[0];
  const double th = glm::radians(double(obj.transform.rotationDegrees.y));
  const glm::dvec3 scale(obj.transform.scale), centre(obj.transform.position);
  auto rot = [&](glm::dvec3 v, double a) {
    return glm::dvec3(std::cos(a) * v.x + std::sin(a) * v.z, v.y,
                      -std::sin(a) * v.x + std::cos(a) * v.z);
  };
  const Light &dir = s.lights[1];
  const glm::dvec3 l = -glm::normalize(glm::dvec3(dir.direction));
  const Material &m = s.materials[obj.material];
  const glm::dvec3 ambient = glm::dvec3(m.ambient) * glm::dvec3(s.lights[0].ambient);
  auto shade = [&](const glm::dvec3 &n) {
    return ambient +
           glm::dvec3(m.diffuse) * glm::dvec3(dir.diffuse) * std::max(glm::dot(n, l), 0.0);
  };
  // Per pixel: the analytic hit (or none) and its value with the right and the wrong normal.
  const int w = int(s.output.width), h = int(s.output.height);
  std::vector<int> hit(std::size_t(w) * h, 0);
  std::vector<glm::dvec3> right(hit.size()), wrong(hit.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Ray ray = pixelRay(s, x, y);
      const glm::dvec3 o0 = rot(ray.origin - centre, -th) / scale;
      const glm::dvec3 d0 = rot(ray.direction, -th) / scale;
      const double a = glm::dot(d0, d0), b = 2 * glm::dot(o0, d0), c = glm::dot(o0, o0) - 1;
      const double disc = b * b - 4 * a * c;
      if (disc <= 0) continue;
      const double t = (-b - std::sqrt(disc)) / (2 * a);
      const glm::dvec3 q = o0 + t * d0; // on the unit sphere
      const std::size_t i = std::size_t(y) * w + x;
      hit[i] = 1;
      right[i] = shade(glm::normalize(rot(q / scale, th)));
      wrong[i] = shade(glm::normalize(rot(q * scale, th)));
    }
  float worstRight = 0, worstWrong = 0;
  std::size_t compared = 0;
  for (int y = 1; y + 1 < h; ++y)
    for (int x = 1; x + 1 < w; ++x) {
      bool inside = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          inside =
              inside && hit[std::size_t(y + dy) * w + x + dx] && isCovered(img.at(x + dx, y + dy));
      if (!inside) continue;
      ++compared;
      const std::size_t i = std::size_t(y) * w + x;
      const glm::dvec3 g(glm::vec3(img.at(x, y)));
      worstRight = std::max(worstRight, float(glm::length(g - right[i])));
      worstWrong = std::max(worstWrong, float(glm::length(g - wrong[i])));
    }
  // Faceting (96 × 48, stretched 4× in x) leaves a few 1e-3 between the interpolated and the
  // analytic normal; the model-matrix normal is off by tenths.
  constexpr float kFacetTolerance = 0.01f;
  EXPECT_GT(compared, 500u);
  EXPECT_LT(worstRight, kFacetTolerance) << "inverse-transpose normals vs the analytic ellipsoid";
  EXPECT_GT(worstWrong, 10 * kFacetTolerance) << "the test could not tell a wrong normal matrix";
  std::printf("ellipsoid: %zu pixels, max |gpu − analytic| %.4g (model-matrix normals: %.3g)\n",
              compared, worstRight, worstWrong);
}

// --- mirrored transforms: the image is the flip of the unmirrored twin ---------------------------

// The scene reflected in the plane x = 0: an object with scale (−sx, …) mirrored is the object
// with scale (sx, …), rotation (θx, −θy, −θz) and position (−x, y, z) seen in the mirror.
Scene mirroredTwin(const Scene &s) {
  Scene t = s;
  for (Object &o : t.objects) {
    o.transform.scale.x = -o.transform.scale.x;
    o.transform.rotationDegrees.y = -o.transform.rotationDegrees.y;
    o.transform.rotationDegrees.z = -o.transform.rotationDegrees.z;
    o.transform.position.x = -o.transform.position.x;
  }
  for (Light &l : t.lights) {
    l.position.x = -l.position.x;
    l.direction.x = -l.direction.x;
  }
  return t;
}

TEST_F(GpuTest, MirroredTransformIsTheFlipOfTheUnmirroredTwin) {
  const Scene s = loadHardScene("mirrored.json");
  ASSERT_EQ(s.camera.position.x, 0.0f);
  ASSERT_EQ(s.camera.target.x, 0.0f);
  const Scene twin = mirroredTwin(s);
  for (ShadingMethod method : kAllShadingMethods) {
    SCOPED_TRACE(toString(method));
    const ImageF a = render(s, {.shading = method}), b = render(twin, {.shading = method});
    const int w = int(a.width), h = int(a.height);
    std::size_t covered = 0, compared = 0, differ = 0, coverageDiff = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const glm::vec4 p = a.at(x, y), q = b.at(w - 1 - x, y);
        covered += p.a > 0.5f;
        coverageDiff += (p.a > 0.5f) != (q.a > 0.5f);
        if (p.a < 0.5f || q.a < 0.5f) continue;
        ++compared;
        differ += glm::length(glm::vec3(p - q)) > 2e-3f;
      }
    EXPECT_GT(covered, std::size_t(w * h / 10));
    EXPECT_LE(coverageDiff, covered / 100 + 4);
    EXPECT_LE(differ, compared / 100 + 4) << "of " << compared;
  }
}

// --- the NaN/Inf detector ------------------------------------------------------------------------

TEST(Detector, FindsInjectedNaNAndInfBlocksExactly) {
  ImageF img = makeImage(16, 12, glm::vec4(0.5f, 0.25f, 0.125f, 1.0f));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  for (int y = 3; y < 5; ++y)
    for (int x = 2; x < 5; ++x) img.at(x, y) = glm::vec4(nan, -nan, nan, 1.0f); // 3×2 block
  for (int y = 8; y < 10; ++y)
    for (int x = 10; x < 12; ++x) img.at(x, y) = glm::vec4(inf, -inf, 0.5f, 1.0f); // 2×2 block
  img.at(15, 11) = glm::vec4(-0.25f, 0.5f, 0.5f, 1.0f);                            // one negative
  img.at(0, 11) = glm::vec4(glm::vec3(kBackgroundSentinel), 0.0f);                 // background
  const FloatScan s = scanImage(img);
  EXPECT_EQ(s.nan, 3u * 2u * 3u);
  EXPECT_EQ(s.inf, 2u * 2u * 2u);
  EXPECT_EQ(s.negative, 1u) << "the sentinel background never counts as negative";
  EXPECT_EQ(s.covered, 16u * 12u - 1u);
  ASSERT_TRUE(s.firstNonFinite.has_value());
  EXPECT_EQ(*s.firstNonFinite, glm::uvec2(2, 3));
  // By bit pattern: a NaN made at run time (no constant the compiler could fold) is found too.
  volatile float zero = 0.0f;
  EXPECT_TRUE(isNaNBits(zero / zero));
  EXPECT_TRUE(isNonFinite(1.0f / zero));
  EXPECT_FALSE(isNonFinite(std::numeric_limits<float>::max()));
  EXPECT_FALSE(isNonFinite(std::numeric_limits<float>::denorm_min()));
}

// What 8-bit output makes of them: NaN and −Inf become 0, +Inf becomes 255 (the encoding clamps,
// NaN → 0 explicitly): the defects are hidden, which is why the checker reads floats.
TEST(Detector, EightBitOutputHidesNaNAndInf) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  auto byte = [](float linear) { return std::lround(linearToSrgb(linear) * 255.0f); };
  EXPECT_EQ(byte(nan), 0);
  EXPECT_EQ(byte(-nan), 0);
  EXPECT_EQ(byte(inf), 255);
  EXPECT_EQ(byte(-inf), 0);
  ImageF img = makeImage(8, 8, glm::vec4(0.5f, 0.5f, 0.5f, 1.0f));
  img.at(1, 1) = glm::vec4(nan, nan, nan, 1.0f);
  img.at(6, 6) = glm::vec4(inf, -inf, nan, 1.0f);
  const std::filesystem::path png = testOutputDir() / "detector_hidden.png";
  ASSERT_TRUE(writeImage(png, img).ok());
  Result<ImageF> back = readImage(png);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(scanImage(*back).nan + scanImage(*back).inf, 0u) << "8-bit keeps no NaN or Inf";
  EXPECT_EQ(glm::vec3(back->at(1, 1)), glm::vec3(0.0f));
  EXPECT_EQ(glm::vec3(back->at(6, 6)), glm::vec3(1.0f, 0.0f, 0.0f));
  EXPECT_NEAR(back->at(0, 0).r, 0.5f, 3e-3f);
}

// The same on the GPU: a UNORM target stores NaN as 0 (Vulkan's float → UNORM conversion), so
// the naive pow's NaN pixels are indistinguishable from black ones.
TEST_F(GpuTest, EightBitTargetHidesTheNaNsAFloatTargetShows) {
  Scene s = withSentinelBackground(loadHardScene("negative_pow_base.json"));
  const FrameOptions naive{.shading = ShadingMethod::Phong, .naive = gpu::kNaiveUnguardedPow};
  const ImageF f = render(s, naive);
  s.output.background = glm::vec3(0.0f);
  const ImageF u = render(s, naive, ColorFormat::Unorm8);
  std::size_t nanPixels = 0;
  for (std::size_t i = 0; i < f.pixels.size(); ++i) {
    if (!isNaNBits(f.pixels[i].r)) continue;
    ++nanPixels;
    EXPECT_EQ(u.pixels[i].r, 0.0f) << "pixel " << i;
  }
  EXPECT_GT(nanPixels, 100u);
  EXPECT_EQ(scanImage(u).nan + scanImage(u).inf, 0u);
}

// --- the analytic bound --------------------------------------------------------------------------

TEST(AnalyticBound, UsesTheShaderClampsAndTheDistanceToTheObjects) {
  Scene s;
  Material m;
  m.ambient = glm::vec3(0.5f);
  m.diffuse = glm::vec3(1.0f);
  m.specular = glm::vec3(0.0f);
  s.materials = {m};
  Object plane;
  plane.mesh.type = MeshType::Plane; // y = 0, x and z in [−1, 1]
  s.objects = {plane};
  Light point;
  point.type = LightType::Point;
  point.diffuse = glm::vec3(1.0f);
  point.ambient = glm::vec3(0.2f);
  point.attenuation = {0.0f, 0.0f, 1.0f};
  point.position = {0.0f, 1e-6f, 0.0f}; // closer than the clamp: f_max = 1/max(1e-8, 1e-8)
  s.lights = {point};
  EXPECT_NEAR(analyticBound(s).r, 0.5 * 0.2 + 1e8, 1e8 * 2e-4);
  s.lights[0].position = {0.0f, 2.0f, 0.0f}; // 2 above the plane: f_max = 1/4
  EXPECT_NEAR(analyticBound(s).r, 0.1 + 0.25, 1e-4);
  s.lights[0].position = {4.0f, 0.0f, 0.0f}; // 3 beside its edge: f_max = 1/9
  EXPECT_NEAR(analyticBound(s).r, 0.1 + 1.0 / 9.0, 1e-4);
  s.lights[0].type = LightType::Directional; // f = 1
  EXPECT_NEAR(analyticBound(s).r, 0.1 + 1.0, 1e-3);
  s.lights[0].type = LightType::Point; // 1e31 × f_max 1e8 overflows a float: reported as Inf
  s.lights[0].position = {0.0f, 0.0f, 0.0f};
  s.lights[0].diffuse = glm::vec3(1e31f);
  EXPECT_TRUE(std::isinf(analyticBound(s).r));
}

// --- load-time errors: what the renderers must never see -----------------------------------------

std::string loadError(const std::string &json) {
  Result<Scene> s = parseScene(json, "inline.json");
  EXPECT_FALSE(s.ok()) << json;
  return s.ok() ? "" : s.error().message;
}

TEST(LoadTime, ZeroLengthOverflowingAndDegenerateValuesAreErrors) {
  EXPECT_EQ(loadError(R"({"lights": [{"type": "directional", "direction": [0, 0, 0]}]})"),
            "inline.json: lights[0].direction: must not be zero-length");
  EXPECT_EQ(loadError(R"({"lights": [{"type": "spot", "direction": [0, -0, 0]}]})"),
            "inline.json: lights[0].direction: must not be zero-length");
  // 1e-46 is below the smallest float denormal: it becomes 0 when stored, so it is zero-length.
  EXPECT_EQ(loadError(R"({"lights": [{"type": "spot", "direction": [1e-46, 0, 0]}]})"),
            "inline.json: lights[0].direction: must not be zero-length");
  // JSON cannot spell NaN; the nearest thing is a number that overflows a double.
  EXPECT_EQ(loadError(R"({"lights": [{"type": "spot", "direction": [1e999, 0, 0]}]})")
                .rfind("inline.json: lights[0].direction[0]: not a finite number", 0),
            0u);
  EXPECT_NE(loadError(R"({"lights": [{"type": "spot", "direction": [NaN, 0, 0]}]})"), "");
  EXPECT_NE(loadError(R"({"lights": [{"type": "point", "position": [1e39, 0, 0]}]})")
                .find("out of range of a 32-bit float"),
            std::string::npos);
  EXPECT_EQ(loadError(R"({"lights": [{"type": "point", "attenuation": [0, 0, 0]}]})"),
            "inline.json: lights[0].attenuation: a + b + c must be > 0");
  // a + b + c > 0 in double but 0 as floats: rejected too.
  EXPECT_EQ(loadError(R"({"lights": [{"type": "point", "attenuation": [0, 0, 1e-46]}]})"),
            "inline.json: lights[0].attenuation: a + b + c must be > 0");
  EXPECT_NE(loadError(R"({"lights": [{"type": "spot", "cutoff": 180.001}]})"), "");
  EXPECT_NE(loadError(R"({"materials": {"m": {"shininess": -1}}})"), "");
  EXPECT_NE(loadError(R"({"objects": [{"mesh": {"type": "sphere"}, "scale": [1, 0, 1]}]})"), "");
  EXPECT_NE(loadError(R"({"objects": [{"mesh": {"type": "sphere"}, "scale": [1, 1e-7, 1]}]})"), "");
  // The extremes the hard cases use load.
  EXPECT_TRUE(parseScene(R"({"lights": [{"type": "spot", "direction": [1e-30, 0, 0],
                                          "cutoff": 180, "attenuation": [0, 0, 1]}],
                             "objects": [{"mesh": {"type": "sphere"}, "scale": [1e-6, 1e6, -1]}]})",
                         "inline.json")
                  .ok());
}

// --- randomised valid scenes ---------------------------------------------------------------------

// Builds scene text (so that every scene is valid by the loader's own rules, and loads through it)
// with random lights of every type, including degenerate positions (on a surface, at the camera,
// at an object's centre), random materials including α = 0 and 1e4, random textures (every wrap
// mode and filter, huge, negative and tiny uv scales and offsets, two-stage mappings with random
// proxy frames, per vertex and per fragment), random transforms with mirrored, flattened, tiny
// and huge scales within the loader's limits.
class SceneFuzzer {
public:
  explicit SceneFuzzer(std::uint32_t seed) : rng_(seed) {}

  std::string next(std::uint32_t size) {
    const double scale = std::pow(10.0, uniform(-5.0, 5.0));
    const glm::dvec3 eye = randomDirection(60.0) * (4.0 * scale);
    std::vector<std::string> objects;
    std::vector<glm::dvec3> surfacePoints;
    std::vector<glm::dvec3> centres;
    const int objectCount = 1 + int(uniform(0.0, 3.0));
    for (int i = 0; i < objectCount; ++i) objects.push_back(object(scale, surfacePoints, centres));
    std::vector<std::string> lights = {
        fmt::format(R"({{"type": "ambient", "ambient": {}}})", colour())};
    lights.push_back(
        fmt::format(R"({{"type": "directional", "direction": {}, "diffuse": {}, "specular": {}}})",
                    vec(randomDirection(90.0)), colour(), colour()));
    for (const char *type : {"point", "point", "spot", "spot"}) {
      glm::dvec3 p = randomDirection(90.0) * (uniform(0.5, 3.0) * scale);
      const double where = uniform(0.0, 1.0);
      if (where < 0.25)
        p = surfacePoints[std::size_t(uniform(0.0, double(surfacePoints.size())))];
      else if (where < 0.35)
        p = eye;
      else if (where < 0.45)
        p = centres[0];
      std::string l =
          fmt::format(R"({{"type": "{}", "position": {}, "diffuse": {}, "specular": {}, )"
                      R"("ambient": {}, "attenuation": {})",
                      type, vec(p), colour(), colour(), colour(0.2), attenuation(scale));
      if (std::string(type) == "spot") {
        const double cutoffs[] = {0, 0.01, 10, 45, 89.9, 90, 120, 180, uniform(0.0, 180.0)};
        const double exponents[] = {0, 0, 1, 2.5, 64};
        l += fmt::format(R"(, "direction": {}, "cutoff": {}, "exponent": {})",
                         vec(randomDirection(90.0)), pick(cutoffs), pick(exponents));
      }
      lights.push_back(l + "}");
    }
    const char *methods[] = {"flat", "gouraud", "phong"};
    return fmt::format(
        R"({{"camera": {{"position": {}, "target": [0, 0, 0], "fov_y": {}, "near": {}, "far": {}}},
 "output": {{"width": {}, "height": {}, "shading": "{}"}},
 "lights": [{}],
 "objects": [{}]}})",
        vec(eye), uniform(20.0, 90.0), num(0.01 * scale), num(100.0 * scale), size, size,
        pick(methods), fmt::join(lights, ",\n  "), fmt::join(objects, ",\n  "));
  }

private:
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }
  template <class T, std::size_t N> T pick(const T (&values)[N]) {
    return values[std::uniform_int_distribution<std::size_t>(0, N - 1)(rng_)];
  }
  static std::string num(double v) { return fmt::format("{:.9g}", v); }
  static std::string vec(const glm::dvec3 &v) {
    return fmt::format("[{}, {}, {}]", num(v.x), num(v.y), num(v.z));
  }
  // A unit vector at most maxElevation degrees from the horizontal plane.
  glm::dvec3 randomDirection(double maxElevation) {
    const double az = uniform(0.0, 2 * M_PI),
                 el = glm::radians(uniform(-maxElevation, maxElevation));
    return {std::cos(el) * std::cos(az), std::sin(el), std::cos(el) * std::sin(az)};
  }
  std::string colour(double max = 1.0) {
    if (uniform(0.0, 1.0) < 0.1) return "[10000, 5000, 1]"; // HDR
    return vec({uniform(0.0, max), uniform(0.0, max), uniform(0.0, max)});
  }
  std::string attenuation(double scale) {
    switch (int(uniform(0.0, 5.0))) {
    case 0:
      return "[1, 0, 0]";
    case 1:
      return "[0, 0, 1]"; // 1/d²: singular at the light
    case 2:
      return vec({0.0, 1.0 / scale, 0.0});
    case 3:
      return vec({1.0, 0.0, 1.0 / (scale * scale)});
    default:
      return vec({uniform(0.0, 1.0), 0.0, uniform(0.01, 1.0) / (scale * scale)});
    }
  }
  std::string material() {
    const double shininess[] = {0, 1e-4, 1, 2.6, 32, 128, 1e4};
    const char *models[] = {"phong", "blinn"};
    return fmt::format(R"({{"ambient": {}, "diffuse": {}, "specular": {}, "shininess": {}, )"
                       R"("specular_model": "{}"{}}})",
                       colour(), colour(), colour(), pick(shininess), pick(models),
                       uniform(0.0, 1.0) < 0.4 ? ", " + texture() : std::string());
  }
  // A procedural texture with random sampling, uv transform (large and negative included) and,
  // half the time, a two-stage mapping with a random proxy frame.
  std::string texture() {
    const char *sources[] = {R"("checker": {"size": 8, "resolution": 32})",
                             R"("brick": {"resolution": 64, "mortar": 0.05})",
                             R"("uv_grid": {"cells": 4, "resolution": 32})"};
    const char *wraps[] = {"repeat", "mirror", "clamp", "border"};
    const char *filters[] = {"nearest", "linear", "trilinear"};
    const double scales[] = {1, -3, 0.01, 100, 1e5};
    const double offsets[] = {0, -3.75, 1e4, -1e6};
    std::string t =
        fmt::format(R"("texture": {{{}, "wrap": ["{}", "{}"], "filter": "{}", "anisotropy": {}, )"
                    R"("scale": [{}, {}], "offset": [{}, {}], "rotation": {}}})",
                    pick(sources), pick(wraps), pick(wraps), pick(filters),
                    pick({1.0, 1.0, 4.0, 16.0}), num(pick(scales)), num(pick(scales)),
                    num(pick(offsets)), num(pick(offsets)), num(uniform(-720.0, 720.0)));
    if (uniform(0.0, 1.0) < 0.5) return t;
    const char *proxies[] = {"plane", "cylinder", "sphere", "box"};
    const char *methods[] = {"proxy_normal", "object_normal", "centroid"};
    const std::string proxy = pick(proxies), method = pick(methods);
    const bool perFragment = method == "centroid" && proxy != "box" && uniform(0.0, 1.0) < 0.5;
    const double sizes[] = {1e-3, 0.5, 2, 1e3};
    return t +
           fmt::format(R"(, "mapping": {{"proxy": "{}", "method": "{}", "axis": {}, "center": {}, )"
                       R"("radius": {}, "height": {}, "size": [{}, {}], "per_fragment": {}}})",
                       proxy, method, vec(randomDirection(90.0)),
                       vec(glm::dvec3(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1))),
                       num(pick(sizes)), num(pick(sizes)), num(pick(sizes)), num(pick(sizes)),
                       perFragment ? "true" : "false");
  }
  template <class T> T pick(std::initializer_list<T> values) {
    return *(values.begin() +
             std::uniform_int_distribution<std::size_t>(0, values.size() - 1)(rng_));
  }
  static double clampScale(double v) {
    const double m =
        std::clamp(std::abs(v), kMinScaleMagnitude * 1.001, kMaxScaleMagnitude * 0.999);
    return v < 0 ? -m : m;
  }
  std::string object(double scale, std::vector<glm::dvec3> &surface,
                     std::vector<glm::dvec3> &centres) {
    const char *types[] = {"sphere", "icosphere", "plane", "cube", "cylinder", "cone", "torus"};
    const std::string type = pick(types);
    const auto seg = [&] { return 3 + int(uniform(0.0, 22.0)); };
    std::string mesh;
    MeshDesc desc;
    if (type == "sphere") {
      desc = {.type = MeshType::Sphere,
              .segments = std::uint32_t(seg()),
              .rings = std::uint32_t(2 + int(uniform(0.0, 10.0)))};
      mesh = fmt::format(R"("segments": {}, "rings": {})", desc.segments, desc.rings);
    } else if (type == "icosphere") {
      desc = {.type = MeshType::Icosphere, .subdivisions = std::uint32_t(uniform(0.0, 3.0))};
      mesh = fmt::format(R"("subdivisions": {})", desc.subdivisions);
    } else if (type == "plane") {
      desc = {.type = MeshType::Plane,
              .planeSubdivisions = {1u + std::uint32_t(uniform(0.0, 4.0)), 1u}};
      mesh = fmt::format(R"("subdivisions": [{}, 1])", desc.planeSubdivisions.x);
    } else if (type == "cube") {
      desc = {.type = MeshType::Cube};
    } else if (type == "cylinder" || type == "cone") {
      desc = {.type = type == "cone" ? MeshType::Cone : MeshType::Cylinder,
              .segments = std::uint32_t(seg())};
      mesh = fmt::format(R"("segments": {})", desc.segments);
    } else {
      desc = {.type = MeshType::Torus,
              .tube = float(uniform(0.01, 0.5)),
              .segments = std::uint32_t(seg()),
              .rings = std::uint32_t(3 + int(uniform(0.0, 8.0)))};
      mesh = fmt::format(R"("tube": {}, "segments": {}, "rings": {})", num(desc.tube),
                         desc.segments, desc.rings);
    }
    Transform t;
    glm::dvec3 s;
    for (int c = 0; c < 3; ++c) {
      double v = scale * uniform(0.3, 1.5) * (uniform(0.0, 1.0) < 0.15 ? -1.0 : 1.0);
      if (uniform(0.0, 1.0) < 0.1) v *= 1e-3; // flattened
      s[c] = clampScale(v);
    }
    t.scale = glm::vec3(s);
    t.rotationDegrees = glm::vec3(uniform(-180, 180), uniform(-180, 180), uniform(-180, 180));
    t.position = glm::vec3(glm::dvec3(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)) * scale);
    // Surface points for lights: mesh vertices in world space, as the loader will place them.
    const Mesh m = buildMesh(desc);
    const glm::dmat4 model(modelMatrix(t));
    for (int k = 0; k < 4; ++k) {
      const Vertex &v = m.vertices[std::size_t(uniform(0.0, double(m.vertices.size())))];
      surface.push_back(glm::dvec3(model * glm::dvec4(glm::dvec3(v.position), 1.0)));
    }
    centres.push_back(glm::dvec3(t.position));
    return fmt::format(
        R"({{"mesh": {{"type": "{}"{}}}, "material": {}, "position": {}, "rotation": {}, )"
        R"("scale": {}}})",
        type, mesh.empty() ? "" : ", " + mesh, material(), vec(glm::dvec3(t.position)),
        vec(glm::dvec3(t.rotationDegrees)), vec(s));
  }

  std::mt19937 rng_;
};

std::uint32_t fuzzSeed() {
  if (const char *env = std::getenv("SHADELAB_FUZZ_SEED"))
    return std::uint32_t(std::strtoul(env, nullptr, 0));
  return 20240611u;
}

TEST_F(GpuTest, RandomValidScenesAreFiniteAndWithinTheBound) {
  const std::uint32_t seed = fuzzSeed();
  SCOPED_TRACE(fmt::format("SHADELAB_FUZZ_SEED={}", seed));
  SceneFuzzer fuzzer(seed);
  constexpr int kScenes = 200;
  // Gouraud's interpolation makes a pixel slightly negative in about 1 of 300 random scenes on
  // lavapipe (the known issue of gouraud_steep_interpolation.json, found by this test): counted
  // and printed while that entry stands, failed once it is removed.
  const bool gouraudNegativesKnown =
      hardCase("gouraud_steep_interpolation.json").knownToFail(ShadingMethod::Gouraud);
  std::size_t knownIssueRenders = 0;
  int failures = 0;
  std::size_t covered = 0, renders = 0;
  for (int i = 0; i < kScenes && failures < 3; ++i) {
    const std::string text = fuzzer.next(64);
    Result<Scene> scene = parseScene(text, fmt::format("fuzz-{}-{}.json", seed, i));
    ASSERT_TRUE(scene.ok()) << scene.error().message << "\n" << text;
    CheckOptions o;
    o.compare = false; // degenerate lights make the reference comparison meaningless at spots
    const CheckResult r = checkScene(renderer, *scene, o);
    bool passed = true;
    for (const MethodCheck &m : r.methods) {
      covered += m.scan.covered;
      ++renders;
      if (m.passed()) continue;
      const bool onlyNegatives = m.scan.nan + m.scan.inf + m.aboveBound == 0;
      if (gouraudNegativesKnown && m.method == ShadingMethod::Gouraud && onlyNegatives) {
        ++knownIssueRenders;
        std::printf("known issue (seed %u, scene %d): %s\n", seed, i, describe(m, o).c_str());
        continue;
      }
      passed = false;
    }
    if (!passed) {
      ++failures;
      const std::filesystem::path path = testOutputDir() / fmt::format("fuzz_{}_{}.json", seed, i);
      std::ofstream(path) << text;
      ADD_FAILURE() << "seed " << seed << ", scene " << i << " (written to " << path.string()
                    << "):" << describeAll(r, o);
    }
  }
  std::printf("seed %u: %zu renders, %.0f covered pixels per render on average, %zu with the "
              "known Gouraud issue\n",
              seed, renders, double(covered) / double(std::max<std::size_t>(renders, 1)),
              knownIssueRenders);
  EXPECT_GT(covered, renders * 64 * 64 / 20) << "the random scenes are mostly empty";
  if (failures) std::printf("rerun with SHADELAB_FUZZ_SEED=%u\n", seed);
}

// --- the command ---------------------------------------------------------------------------------

using CliRun = test::CommandResult;

CliRun shadelab(const std::string &args) { return test::runShadelab(args); }

std::size_t countOf(const std::string &s, const std::string &what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

TEST(CheckCommand, OneLinePerScenePerPipelineAndTheExitStatus) {
  const std::string a = hardScenePath("light_behind.json"),
                    b = hardScenePath("renormalisation.json");
  const CliRun ok = shadelab("check " + a + " " + b);
  EXPECT_EQ(ok.status, 0) << ok.output;
  EXPECT_EQ(countOf(ok.output, " PASS "), 6u) << ok.output;
  EXPECT_EQ(countOf(ok.output, "\n"), 6u) << ok.output;

  const CliRun one = shadelab("check --shading phong --tolerance 0.01 " + b);
  EXPECT_EQ(one.status, 0) << one.output;
  EXPECT_EQ(countOf(one.output, "phong   PASS"), 1u) << one.output;
  EXPECT_NE(one.output.find("above 0.01"), std::string::npos) << one.output;

  const CliRun naive = shadelab("check --naive 2 --shading phong " + b);
  EXPECT_EQ(naive.status, 1) << naive.output;
  EXPECT_EQ(countOf(naive.output, " FAIL "), 1u) << naive.output;
  EXPECT_NE(naive.output.find("worst ("), std::string::npos) << naive.output;

  const CliRun missing = shadelab("check " + hardScenePath("no_such_case.json"));
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.output.find("no_such_case.json: cannot open"), std::string::npos)
      << missing.output;
}

} // namespace
// Scenes that are not hard cases get the texture tolerance exactly when they sample textures.
TEST(CheckOptions, TexturedScenesGetTheTextureTolerance) {
  Scene s;
  s.materials.push_back(Material{});
  s.objects.push_back(Object{});
  EXPECT_EQ(defaultCheckOptions(s).tolerance, CheckOptions{}.tolerance);
  s.materials[0].texture = TextureRef{};
  EXPECT_EQ(defaultCheckOptions(s).tolerance, kTextureTolerance);
  EXPECT_EQ(defaultCheckOptions(s).allowedMismatchFraction, kTextureMismatchFraction);
}

} // namespace sl::test
