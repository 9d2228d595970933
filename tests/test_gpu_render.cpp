// GPU renders of the three pipelines on the default device (lavapipe in CI), validation layer on,
// compared with the CPU reference (engine/reference/raster_reference.h), which runs the same
// lighting header at the same places. Tolerances are stated per test; a failing comparison
// writes gpu/reference/diff EXR images to the test output folder.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>

#include <glm/gtc/matrix_transform.hpp>

#include "gpu_fixture.h"
#include <fstream>

#include "reference/exact_reference.h"
#include "image/metrics.h"
#include "render/features.h"
#include "scene/primitives.h"
#include "io/scene_loader.h"
#include "scene/transform.h"

namespace sl::test {
namespace {

namespace fs = std::filesystem;

// GPU and CPU run the same float formulas; differences come from FMA contraction, the built-ins'
// approximations and, for interpolated pipelines, where the rasteriser samples a triangle.
//
// Flat shading interpolates nothing (one colour per face, from the compute pass), so Vulkan's
// precision rules bound it on any device: inversesqrt within 2 ulp, exp2/log2 within 3 ulp and
// log2 within 2^-21 absolute, so a run-time pow(b, α) within ln2·α·2^-21 relative (7.9e-6 at
// α = 24; integer α is compiled to multiplies, exact to a few ulp), on values ≤ 1.3: 1e-5 covers
// it with room. lavapipe measures 1.2e-7.
constexpr float kFlatTolerance = 1e-5f;
// Gouraud and Phong also interpolate, and Vulkan sets no precision for interpolation (only at
// least 4 sub-pixel bits for vertex positions), so there is no device-independent bound: this is
// about 2× the largest difference measured on lavapipe (1.4e-4, Gouraud and Phong on the 24×12 and
// 32×16 spheres, α = 24); a device that interpolates less precisely shows here first.
constexpr float kInterpolatedTolerance = 3e-4f;

float toleranceFor(ShadingMethod m) {
  return m == ShadingMethod::Flat ? kFlatTolerance : kInterpolatedTolerance;
}

Scene baseScene(std::uint32_t size = 128) {
  Scene s;
  s.output.width = size;
  s.output.height = size;
  s.output.background = {0.02f, 0.03f, 0.04f};
  s.camera.position = {0.0f, 1.2f, 3.5f};
  s.camera.target = {0.0f, 0.0f, 0.0f};
  Material m;
  m.ambient = {0.1f, 0.05f, 0.05f};
  m.diffuse = {0.7f, 0.4f, 0.3f};
  m.specular = {0.5f, 0.5f, 0.5f};
  m.shininess = 24.0f;
  s.materials.push_back(m);
  return s;
}

Object sphereObject(std::uint32_t segments = 24, std::uint32_t rings = 12) {
  Object o;
  o.mesh.type = MeshType::Sphere;
  o.mesh.segments = segments;
  o.mesh.rings = rings;
  return o;
}

Object planeObject() {
  Object o;
  o.mesh.type = MeshType::Plane;
  o.mesh.planeSize = {3.0f, 3.0f};
  o.mesh.planeSubdivisions = {6, 6};
  o.transform.position = {0.0f, -0.6f, 0.0f};
  return o;
}

Light ambientLight() {
  Light l;
  l.type = LightType::Ambient;
  l.ambient = glm::vec3(0.2f);
  return l;
}

Light light(const std::string &type) {
  Light l;
  l.diffuse = {0.9f, 0.8f, 0.7f};
  l.specular = glm::vec3(0.8f);
  l.ambient = glm::vec3(0.05f);
  if (type == "point") {
    l.type = LightType::Point;
    l.position = {1.5f, 2.0f, 2.0f};
    l.attenuation = {1.0f, 0.1f, 0.05f};
  } else if (type == "directional") {
    l.type = LightType::Directional;
    l.direction = glm::normalize(glm::vec3(-1.0f, -1.5f, -1.0f));
  } else {
    l.type = LightType::Spot;
    l.position = {0.5f, 3.0f, 1.0f};
    l.direction = glm::normalize(glm::vec3(-0.2f, -1.0f, -0.3f));
    l.cutoffDegrees = 25.0f;
    l.exponent = 2.0f;
    l.attenuation = {1.0f, 0.05f, 0.0f};
  }
  return l;
}

// --- the lecture's worked diffuse example -------------------------------------------------------

class LectureExample : public GpuTest, public ::testing::WithParamInterface<ShadingMethod> {};

TEST_P(LectureExample, EveryCoveredPixelIsTheWorkedValue) {
  Result<Scene> scene =
      loadSceneFile(std::string(SHADELAB_SOURCE_DIR) + "/data/scenes/lecture_example.json");
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  const ImageF img = render(*scene, {.shading = GetParam()});
  std::size_t covered = 0;
  for (const glm::vec4 &p : img.pixels) {
    if (p.a < 0.5f) continue;
    ++covered;
    ASSERT_NEAR(p.r, 0.3535f, 1e-4f);
    ASSERT_NEAR(p.g, 0.2121f, 1e-4f);
    ASSERT_NEAR(p.b, 0.0f, 1e-4f);
  }
  EXPECT_GT(covered, img.pixels.size() / 2);
}

INSTANTIATE_TEST_SUITE_P(AllMethods, LectureExample, ::testing::ValuesIn(kAllShadingMethods),
                         [](const auto &info) { return std::string(toString(info.param)); });

// --- each pipeline against the CPU reference
// ------------------------------------------------------

struct ReferenceCase {
  ShadingMethod method;
  const char *shape;
  const char *light;
};

class MatchesReference : public GpuTest, public ::testing::WithParamInterface<ReferenceCase> {};

TEST_P(MatchesReference, WithinTolerance) {
  const ReferenceCase p = GetParam();
  Scene s = baseScene();
  s.objects.push_back(std::string(p.shape) == "sphere" ? sphereObject() : planeObject());
  s.lights = {ambientLight(), light(p.light)};
  const ImageF gpu = render(s, {.shading = p.method});
  const ImageF ref = renderRasterReference(s, {.shading = p.method});
  expectMatchesReference(gpu, ref, toleranceFor(p.method));
}

std::vector<ReferenceCase> referenceCases() {
  std::vector<ReferenceCase> cases;
  for (ShadingMethod m : kAllShadingMethods)
    for (const char *shape : {"sphere", "plane"})
      for (const char *l : {"point", "directional", "spot"}) cases.push_back({m, shape, l});
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Pipelines, MatchesReference, ::testing::ValuesIn(referenceCases()),
                         [](const auto &info) {
                           return std::string(toString(info.param.method)) + "_" +
                                  info.param.shape + "_" + info.param.light;
                         });

TEST_F(GpuTest, MixedScenePerObjectMethodsAndBlinnMatchReference) {
  Scene s = baseScene(160);
  Material blinn = s.materials[0];
  blinn.specularModel = SpecularModel::Blinn;
  blinn.shininess = 64;
  s.materials.push_back(blinn);
  for (int i = 0; i < 3; ++i) {
    Object o = sphereObject(16, 8);
    o.transform.position = {-1.2f + 1.2f * float(i), 0.0f, 0.0f};
    o.transform.scale = glm::vec3(0.5f);
    o.shading = kAllShadingMethods[i];
    o.material = std::uint32_t(i % 2);
    s.objects.push_back(o);
  }
  s.objects.push_back(planeObject());
  s.lights = {ambientLight(), light("point"), light("directional"), light("spot")};
  // Blinn α = 64 on 16×8 spheres has the steepest highlights here: 2.2e-4 measured, so 2× that.
  expectMatchesReference(render(s), renderRasterReference(s), 5e-4f);
}

TEST_F(GpuTest, NonUniformAndMirroredTransformsMatchReference) {
  Scene s = baseScene();
  Object stretched = sphereObject(32, 16);
  stretched.transform.scale = {1.4f, 0.6f, 0.8f};
  stretched.transform.rotationDegrees = {20.0f, 30.0f, 10.0f};
  stretched.transform.position = {-0.7f, 0.0f, 0.0f};
  Object mirrored = sphereObject(32, 16);
  mirrored.transform.scale = {-0.6f, 0.6f, 0.6f};
  mirrored.transform.position = {0.9f, 0.0f, 0.0f};
  s.objects = {stretched, mirrored};
  s.lights = {ambientLight(), light("point")};
  for (ShadingMethod m : kAllShadingMethods) {
    SCOPED_TRACE(toString(m));
    expectMatchesReference(render(s, {.shading = m}), renderRasterReference(s, {.shading = m}),
                           toleranceFor(m));
  }
}

// --- flat: one colour per triangle, independent of vertex order
// -----------------------------------

TEST_F(GpuTest, FlatTrianglesAreUniformAndIndependentOfVertexOrder) {
  Scene s = baseScene();
  s.objects.push_back(sphereObject(12, 6));
  s.lights = {ambientLight(), light("point")};
  const Mesh mesh = buildMesh(s.objects[0].mesh);
  Mesh rotated = mesh;
  for (std::size_t t = 0; t + 2 < rotated.indices.size(); t += 3)
    std::rotate(rotated.indices.begin() + t, rotated.indices.begin() + t + 1,
                rotated.indices.begin() + t + 3);
  const std::vector<Mesh> original{mesh}, rotatedMeshes{rotated};
  const ImageF a = render(s, {.shading = ShadingMethod::Flat}, ColorFormat::Float32, &original);
  const ImageF b =
      render(s, {.shading = ShadingMethod::Flat}, ColorFormat::Float32, &rotatedMeshes);
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  EXPECT_EQ(0, std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(glm::vec4)))
      << "rotating each triangle's vertices changed the flat image";

  // Every pixel takes one of the per-triangle colours of the CPU reference, and the reference's
  // triangles (one colour each) match where both agree on the triangle.
  const ImageF ref = renderRasterReference(s, {.shading = ShadingMethod::Flat});
  std::set<std::tuple<float, float, float>> refColours;
  for (const glm::vec4 &p : ref.pixels)
    if (p.a > 0.5f) refColours.insert({p.r, p.g, p.b});
  EXPECT_LE(refColours.size(), mesh.triangleCount());
  std::set<std::tuple<float, float, float>> gpuColours;
  for (const glm::vec4 &p : a.pixels)
    if (p.a > 0.5f) gpuColours.insert({p.r, p.g, p.b});
  EXPECT_LE(gpuColours.size(), mesh.triangleCount())
      << "flat image has more colours than triangles";
  // A pixel centre exactly on a shared edge goes to whichever triangle the device's tie-break
  // rule picks (lavapipe and the reference agree: 0 of 5210 pixels measured).
  expectMatchesReference(a, ref, kFlatTolerance, 0.002);
}

// --- Gouraud misses the highlight that Phong finds ----------------------------------------------

TEST_F(GpuTest, GouraudSmearsTheHighlightPhongFinds) {
  Scene s = baseScene();
  s.materials[0].specular = glm::vec3(1.0f);
  s.materials[0].shininess = 64.0f;
  s.materials[0].diffuse = glm::vec3(0.2f);
  s.objects.push_back(sphereObject(8, 4));
  Light l = light("point");
  l.position = {0.3f, 1.0f, 4.0f}; // highlight lands inside a coarse face, away from vertices
  l.attenuation = {1.0f, 0.0f, 0.0f};
  s.lights = {l};
  const ImageF phong = render(s, {.shading = ShadingMethod::Phong});
  const ImageF gouraud = render(s, {.shading = ShadingMethod::Gouraud});
  auto peak = [](const ImageF &img) {
    float m = 0;
    for (const glm::vec4 &p : img.pixels)
      if (p.a > 0.5f) m = std::max(m, p.g);
    return m;
  };
  EXPECT_GT(peak(phong), 0.9f);
  EXPECT_LT(peak(gouraud), peak(phong) - 0.3f)
      << "phong " << peak(phong) << ", gouraud " << peak(gouraud);
}

// --- attenuation and spot values at chosen pixels
// -------------------------------------------------

// The world point where the ray through pixel (x, y)'s centre meets the plane y = h.
glm::dvec3 pixelOnPlane(const Scene &s, int x, int y, double h) {
  const glm::dmat4 inv = glm::inverse(glm::dmat4(
      projectionMatrix(s.camera, float(s.output.width) / s.output.height) * viewMatrix(s.camera)));
  const double ndcX = (x + 0.5) / s.output.width * 2.0 - 1.0,
               ndcY = (y + 0.5) / s.output.height * 2.0 - 1.0;
  glm::dvec4 nearP = inv * glm::dvec4(ndcX, ndcY, 0.0, 1.0),
             farP = inv * glm::dvec4(ndcX, ndcY, 1.0, 1.0);
  const glm::dvec3 a = glm::dvec3(nearP) / nearP.w, b = glm::dvec3(farP) / farP.w;
  const double t = (h - a.y) / (b.y - a.y);
  return a + t * (b - a);
}

TEST_F(GpuTest, AttenuationAndSpotCutoffFollowTheFormula) {
  Scene s = baseScene(96);
  s.camera.position = {0.0f, 4.0f, 0.0f};
  s.camera.up = {0.0f, 0.0f, -1.0f};
  s.camera.fovYDegrees = 60.0f;
  Object plane;
  plane.mesh.type = MeshType::Plane;
  plane.mesh.planeSize = {8.0f, 8.0f};
  s.objects = {plane};
  Material &m = s.materials[0];
  m.ambient = glm::vec3(0.3f);
  m.diffuse = glm::vec3(0.8f);
  m.specular = glm::vec3(0.0f);
  Light spot;
  spot.type = LightType::Spot;
  spot.position = {0.0f, 1.0f, 0.0f};
  spot.direction = {0.0f, -1.0f, 0.0f};
  spot.cutoffDegrees = 40.0f;
  spot.attenuation = {1.0f, 0.5f, 0.25f};
  spot.diffuse = glm::vec3(1.0f);
  spot.ambient = glm::vec3(0.1f);
  s.lights = {spot};
  for (ShadingMethod method : {ShadingMethod::Phong, ShadingMethod::Gouraud}) {
    SCOPED_TRACE(toString(method));
    const ImageF img = render(s, {.shading = method});
    int inside = 0, outside = 0;
    for (int y = 4; y < 96; y += 9)
      for (int x = 4; x < 96; x += 9) {
        const glm::dvec3 p = pixelOnPlane(s, x, y, 0.0);
        const glm::dvec3 toLight = glm::dvec3(spot.position) - p;
        const double d = glm::length(toLight);
        const glm::dvec3 l = toLight / d;
        const double angle = glm::degrees(std::acos(std::clamp(l.y, -1.0, 1.0)));
        const double ambient = 0.3 * 0.1;
        if (std::abs(angle - 40.0) < 4.0) continue; // Gouraud interpolates across the cone edge
        const double f = 1.0 / (1.0 + 0.5 * d + 0.25 * d * d);
        const double expected = angle < 40.0 ? ambient + f * 0.8 * l.y : ambient;
        if (method == ShadingMethod::Gouraud && angle < 40.0)
          continue; // interpolated, not the formula
        (angle < 40.0 ? inside : outside)++;
        EXPECT_NEAR(img.at(x, y).r, expected, angle < 40.0 ? 1e-3 : 1e-6)
            << "pixel " << x << "," << y;
      }
    EXPECT_GT(outside, 10);
    if (method == ShadingMethod::Phong) {
      EXPECT_GT(inside, 5);
    }
  }
}

// --- targets, renderers, validation
// -----------------------------------------------------------------

TEST_F(GpuTest, Srgb8TargetMatchesCpuEncodingOfTheFloatRender) {
  Scene s = baseScene();
  s.objects.push_back(sphereObject());
  s.lights = {ambientLight(), light("point")};
  const ImageF f = render(s);
  useTarget(session, {s.output.width, s.output.height}, ColorFormat::Srgb8);
  renderFrame(renderer, session.scene, s, session.target);
  const std::vector<std::uint8_t> bytes = readbackBytes(session.target);
  int worst = 0;
  for (std::size_t i = 0; i < f.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, std::abs(int(bytes[4 * i + c]) -
                                       int(std::lround(linearToSrgb(f.pixels[i][c]) * 255.0f))));
  EXPECT_LE(worst, 1) << "hardware sRGB encoding differs from ours by more than one step";
}

// A second renderer on the session's context, beside the session's own: the object under test,
// so it is made and freed here; it draws into the session's target.
TEST_F(GpuTest, TwoRenderersInOneProcessAgree) {
  Result<Renderer> second = createRenderer(context);
  ASSERT_TRUE(second.ok()) << second.error().message;
  Scene s = baseScene(64);
  s.objects.push_back(sphereObject());
  s.lights = {ambientLight(), light("spot")};
  const ImageF a = render(s);
  GpuScene gpuScene = uploadScene(*second, s);
  renderFrame(*second, gpuScene, s, session.target);
  const ImageF b = readbackImage(session.target);
  EXPECT_EQ(0, std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(glm::vec4)));
  destroyGpuScene(*second, gpuScene);
  destroyRenderer(*second);
}

// MSAA: against a 4×4-supersampled exact reference, the error along the silhouette falls from
// 1 to 4 samples, and coverage (alpha) becomes fractional there.
TEST_F(GpuTest, MsaaReducesEdgeErrorAgainstASupersampledReference) {
  Scene s = baseScene(96);
  s.objects.push_back(sphereObject(128, 64));
  s.lights = {ambientLight(), light("directional")};
  const ImageF ref = renderExactReference(s, {.samplesPerAxis = 4}).image;
  auto edgeError = [&](std::uint32_t samples) {
    useScene(session, s);
    useTarget(session, {s.output.width, s.output.height}, ColorFormat::Float32, samples);
    renderFrame(renderer, session.scene, s, session.target, {.shading = ShadingMethod::Phong});
    const ImageF img = readbackImage(session.target);
    double sum = 0;
    std::size_t fractional = 0;
    for (std::size_t i = 0; i < img.pixels.size(); ++i) {
      sum += std::abs(double(img.pixels[i].a) - double(ref.pixels[i].a)); // coverage error
      fractional += img.pixels[i].a > 0.01f && img.pixels[i].a < 0.99f;
    }
    return std::pair(sum, fractional);
  };
  ASSERT_TRUE(checkSampleCount(context, 4).ok()) << "every Vulkan device supports 4 samples";
  const auto [error1, fractional1] = edgeError(1);
  const auto [error4, fractional4] = edgeError(4);
  EXPECT_EQ(fractional1, 0u);
  EXPECT_GT(fractional4, 50u);
  std::printf("coverage error against 4x4 supersampling: 1 sample %.2f, 4 samples %.2f (pixels)\n",
              error1, error4);
  EXPECT_LT(error4, 0.6 * error1) << "1 sample: " << error1 << ", 4 samples: " << error4;
}

TEST_F(GpuTest, UnsupportedSampleCountListsTheSupportedOnes) {
  const std::vector<std::uint32_t> counts = supportedSampleCounts(context);
  ASSERT_FALSE(counts.empty());
  EXPECT_EQ(counts.front(), 1u);
  Result<void> bad = checkSampleCount(context, 128);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("supported: 1"), std::string::npos) << bad.error().message;
}

// --- environment: sky, reflection, refraction

Scene environmentScene(float reflect, float refract, float ior, bool fresnel) {
  Scene s = baseScene(96);
  s.environment.enabled = true;
  s.environment.zenith = {0.1f, 0.3f, 0.9f};
  s.environment.horizon = {0.9f, 0.85f, 0.8f};
  s.environment.ground = {0.3f, 0.2f, 0.1f};
  Material &m = s.materials[0];
  m.reflect = reflect;
  m.refractAmount = refract;
  m.ior = ior;
  m.fresnel = fresnel;
  s.objects.push_back(sphereObject(128, 64));
  s.lights = {ambientLight(), light("directional")};
  return s;
}

struct EnvironmentCase {
  const char *name;
  float reflect, refract, ior;
  bool fresnel;
  float tolerance;  // Gouraud and Phong against the raster reference: 2× the measured maximum
  double rmseBound; // against the exact reference: total internal reflection switches colour at
                    // the critical angle, a step that the tessellated normals place slightly off
};

class EnvironmentEffects : public GpuTest, public ::testing::WithParamInterface<EnvironmentCase> {};

// Every pipeline against the raster reference (same header), and Phong against the exact
// reference (exact normals, exact rays): the mirror and refraction directions are right.
TEST_P(EnvironmentEffects, MatchReferencesAndStayFinite) {
  const EnvironmentCase p = GetParam();
  const Scene s = environmentScene(p.reflect, p.refract, p.ior, p.fresnel);
  for (ShadingMethod m : kAllShadingMethods) {
    SCOPED_TRACE(toString(m));
    const ImageF gpu = render(s, {.shading = m});
    for (const glm::vec4 &px : gpu.pixels) ASSERT_TRUE(std::isfinite(px.r + px.g + px.b + px.a));
    expectMatchesReference(gpu, renderRasterReference(s, {.shading = m}),
                           m == ShadingMethod::Flat ? kFlatTolerance : p.tolerance);
    if (m == ShadingMethod::Phong) {
      Result<ImageMetrics> e =
          compareImages(gpu, renderExactReference(s).image, CompareMask::BothCovered);
      ASSERT_TRUE(e.ok());
      EXPECT_LT(e->rmse, p.rmseBound) << "Phong against the exact reference";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Sky, EnvironmentEffects,
    // Measured maxima (Gouraud, Phong): mirror 1.9e-4, glass 4.0e-5 (the general tolerance),
    // total internal reflection 5.4e-4 (the sky's colour jumps at the critical angle).
    ::testing::Values(
        EnvironmentCase{"mirror", 1.0f, 0.0f, 1.5f, false, 4e-4f, 5e-3},
        EnvironmentCase{"fresnel_glass", 1.0f, 0.8f, 1.5f, true, kInterpolatedTolerance, 5e-3},
        EnvironmentCase{"total_internal_reflection", 0.0f, 1.0f, 0.6f, false, 1.1e-3f, 3e-2}),
    [](const auto &info) { return std::string(info.param.name); });

// A mirror sphere under a sky that reads out the reflected ray's height (horizon 0, zenith red,
// ground green: red − green = r.y), no lights: each pixel shows r.y, with r = d − 2(d·n)n for the
// eye ray d and the sphere's normal n at its hit, both written out here (ray-sphere quadratic),
// not through the renderer's headers. Down the centre column the reflection crosses the horizon
// (r.y = 0) where the closed form puts it.
TEST_F(GpuTest, MirrorSphereReflectsTheHorizonWhereTheClosedFormPutsIt) {
  Scene s = environmentScene(1.0f, 0.0f, 1.5f, false);
  s.environment.horizon = {0.0f, 0.0f, 0.0f};
  s.environment.zenith = {1.0f, 0.0f, 0.0f};
  s.environment.ground = {0.0f, 1.0f, 0.0f};
  s.materials[0].ambient = s.materials[0].diffuse = s.materials[0].specular = glm::vec3(0.0f);
  s.lights.clear();
  s.objects[0].mesh.segments = 256; // normals within ~1e-4 of the sphere's
  s.objects[0].mesh.rings = 128;
  const ImageF img = render(s, {.shading = ShadingMethod::Phong});
  const int x = int(s.output.width) / 2;
  std::vector<std::pair<double, double>> column; // (GPU, closed form) r.y of covered pixels
  double worst = 0.0;
  for (int y = 0; y < int(s.output.height); ++y) {
    const Ray ray = pixelRay(s, x, y);
    // |o + t·d|² = 1 for the unit sphere at the origin: t² + 2(o·d)t + |o|² − 1 = 0.
    const double b = glm::dot(ray.origin, ray.direction);
    const double disc = b * b - (glm::dot(ray.origin, ray.origin) - 1.0);
    const glm::vec4 px = img.at(x, y);
    if (disc <= 0.0 || px.a < 0.5f) continue;
    const glm::dvec3 n = ray.origin + (-b - std::sqrt(disc)) * ray.direction;
    const glm::dvec3 r = ray.direction - 2.0 * glm::dot(ray.direction, n) * n;
    column.push_back({double(px.r) - double(px.g), r.y});
    // Away from the silhouette, where the normal turns fastest across a pixel.
    if (disc > 0.05) worst = std::max(worst, std::abs(column.back().first - r.y));
  }
  auto crossings = [&](bool gpu) {
    int n = 0;
    for (std::size_t i = 1; i < column.size(); ++i) {
      const double a = gpu ? column[i - 1].first : column[i - 1].second;
      const double c = gpu ? column[i].first : column[i].second;
      n += (a > 0.0) != (c > 0.0);
    }
    return n;
  };
  std::size_t expectedRow = 0, seenRow = 0;
  for (std::size_t i = 1; i < column.size(); ++i) {
    if ((column[i - 1].second > 0.0) != (column[i].second > 0.0)) expectedRow = i;
    if ((column[i - 1].first > 0.0) != (column[i].first > 0.0)) seenRow = i;
  }
  std::printf("mirror sphere: %zu covered rows, r.y within %.3g of the closed form; the horizon "
              "at covered row %zu (closed form %zu)\n",
              column.size(), worst, seenRow, expectedRow);
  EXPECT_GT(column.size(), 40u);
  EXPECT_EQ(crossings(false), 1);
  EXPECT_EQ(crossings(true), 1);
  EXPECT_EQ(seenRow, expectedRow);
  EXPECT_LT(worst, 1e-3); // 2× the 4.5e-4 measured (Phong on a 256×128 sphere, lavapipe)
  EXPECT_LT(worst, 1e-2);
}

TEST_F(GpuTest, SkyIsTheBackgroundAndOnlyWhereNothingIs) {
  Scene s = environmentScene(0.0f, 0.0f, 1.5f, false);
  const ImageF gpu = render(s);
  const ImageF ref = renderExactReference(s).image;
  double worst = 0;
  for (std::size_t i = 0; i < gpu.pixels.size(); ++i)
    if (gpu.pixels[i].a < 0.5f && ref.pixels[i].a < 0.5f)
      worst = std::max(worst, double(glm::length(glm::vec3(gpu.pixels[i] - ref.pixels[i]))));
  EXPECT_LT(worst, 1e-4) << "sky pixels differ from the exact ray's sky";
  // A material without effects gets no environment code even in a scene with a sky.
  for (const PipelineCreation &c : renderer.creations) {
    if (c.name.rfind("sky", 0) != 0) {
      EXPECT_EQ(c.name.find("environment"), std::string::npos) << c.name;
    }
  }
}

TEST_F(GpuTest, NoEnvironmentMeansNoSkyPipeline) {
  Scene s = baseScene(32);
  s.objects.push_back(sphereObject(8, 4));
  s.materials[0].reflect = 1.0f; // ignored: the scene has no environment
  render(s);
  for (const PipelineCreation &c : renderer.creations) {
    EXPECT_NE(c.name.rfind("sky", 0), 0u) << "a sky pipeline without an environment";
    EXPECT_EQ(c.name.find("environment"), std::string::npos) << c.name;
  }
}

// --- only what a scene uses: passes and pipeline variants
// -----------------------------------------

TEST_F(GpuTest, FlatPassIsRecordedOnlyWhenAnObjectIsFlat) {
  Scene s = baseScene(48);
  s.objects.push_back(sphereObject(12, 6));
  s.lights = {ambientLight(), light("point")};
  useScene(session, s);
  useTarget(session, {48, 48}, ColorFormat::Float32);
  const FrameTiming phong =
      renderFrame(renderer, session.scene, s, session.target, {.shading = ShadingMethod::Phong});
  EXPECT_TRUE(renderer.flatComputePipelines.empty())
      << "a phong-only frame created the flat pass's pipeline";
  const std::vector<std::string> phongPasses = framePasses(deriveFeatures(s, ShadingMethod::Phong));
  EXPECT_EQ(phongPasses.size(), 2u);
  EXPECT_EQ(phongPasses[0].rfind("main", 0), 0u);
  const FrameTiming flat =
      renderFrame(renderer, session.scene, s, session.target, {.shading = ShadingMethod::Flat});
  EXPECT_EQ(renderer.flatComputePipelines.size(), 1u);
  EXPECT_EQ(framePasses(deriveFeatures(s, ShadingMethod::Flat))[0].rfind("flat-faces", 0), 0u);
  if (context.hasPipelineStatistics) {
    EXPECT_EQ(phong.statistics->computeInvocations, 0u);
    EXPECT_GE(flat.statistics->computeInvocations, session.scene.triangleCount);
  }
}

// An integer α is compiled into the pipeline and raised by repeated squaring (lighting.h
// powInteger); the viewer's run-time pow gives the same image to float rounding, and both match
// the reference. α = 200 makes a sharp highlight, where the two would part first.
TEST_F(GpuTest, IntegerShininessCompiledInMatchesPowAtRunTime) {
  for (float alpha : {24.0f, 200.0f}) {
    Scene s = baseScene(96);
    s.materials[0].shininess = alpha;
    s.objects.push_back(sphereObject(32, 16));
    s.lights = {ambientLight(), light("point"), light("directional")};
    for (ShadingMethod m : kAllShadingMethods) {
      const std::size_t before = renderer.creations.size();
      const ImageF compiled = render(s, {.shading = m});
      const std::string name = renderer.creations.size() > before
                                   ? renderer.creations[before].name
                                   : std::string("(no pipeline created)");
      EXPECT_NE(name.find("alpha" + std::to_string(int(alpha))), std::string::npos) << name;
      const ImageF runTime = render(s, {.shading = m, .shininessAtRunTime = true});
      float worst = 0.0f;
      for (std::size_t i = 0; i < compiled.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c)
          worst = std::max(worst, std::abs(compiled.pixels[i][c] - runTime.pixels[i][c]));
      EXPECT_LE(worst, 2e-5f) << toString(m) << " alpha " << alpha;
      // α = 200 is the sharpest highlight here: 4.0e-4 measured in Phong, so 2× that.
      expectMatchesReference(compiled, renderRasterReference(s, {.shading = m}),
                             alpha > 100.0f && m != ShadingMethod::Flat ? 8e-4f : toleranceFor(m));
    }
  }
}

// FrameOptions::shininessAtRunTimeFor (the viewer's live α edits) moves only the materials it
// names to pow at run time: the other keeps its compiled-in α, as `render` draws it.
TEST_F(GpuTest, ShininessAtRunTimeForSwitchesOnlyTheNamedMaterials) {
  Scene s = baseScene(32);
  s.materials.push_back(s.materials[0]);
  s.materials[1].shininess = 200.0f; // materials[0]: 24
  s.objects = {sphereObject(8, 4), sphereObject(8, 4)};
  s.objects[1].material = 1;
  s.objects[1].transform.position = {1.0f, 0.0f, 0.0f};
  s.lights = {ambientLight(), light("point")};
  auto created = [&](const FrameOptions &o) {
    const std::size_t before = renderer.creations.size();
    render(s, o);
    std::string names;
    for (std::size_t i = before; i < renderer.creations.size(); ++i)
      names += renderer.creations[i].name + ";";
    return names;
  };
  // Material 1 edited: material 0's compiled α = 24 and one run-time variant, no α = 200.
  const std::string edited =
      created({.shading = ShadingMethod::Phong, .shininessAtRunTimeFor = {0, 1}});
  EXPECT_EQ(std::count(edited.begin(), edited.end(), ';'), 2) << edited;
  EXPECT_NE(edited.find("alpha24"), std::string::npos) << edited;
  EXPECT_EQ(edited.find("alpha200"), std::string::npos) << edited;
  // Unedited, as `render`: only material 1's compiled α = 200 is new.
  const std::string unedited = created({.shading = ShadingMethod::Phong});
  EXPECT_EQ(std::count(unedited.begin(), unedited.end(), ';'), 1) << unedited;
  EXPECT_NE(unedited.find("alpha200"), std::string::npos) << unedited;
}

TEST_F(GpuTest, EditingALightNeverCreatesAPipelineChangingTheCountDoes) {
  Scene s = baseScene(32);
  s.objects.push_back(sphereObject(8, 4));
  s.lights = {ambientLight(), light("point")};
  useScene(session, s);
  useTarget(session, {32, 32}, ColorFormat::Float32);
  renderFrame(renderer, session.scene, s, session.target);
  const std::size_t created = renderer.creations.size();
  s.lights[1].diffuse = {0.1f, 0.9f, 0.2f};
  s.lights[1].position = {-2.0f, 1.0f, 1.0f};
  s.lights[1].attenuation = {1.0f, 0.5f, 0.5f};
  renderFrame(renderer, session.scene, s, session.target);
  EXPECT_EQ(renderer.creations.size(), created) << "changing a light's values compiled a pipeline";
  s.lights.push_back(light("spot"));
  renderFrame(renderer, session.scene, s, session.target);
  EXPECT_EQ(renderer.creations.size(), created + 1)
      << "a new light type needs exactly one new variant";
}

TEST_F(GpuTest, PipelineCacheIsSavedAndAForeignFileIsIgnored) {
  const fs::path file = testOutputDir() / "pipeline-cache-test.bin";
  fs::remove(file);
  ::setenv("SHADELAB_PIPELINE_CACHE", file.c_str(), 1);
  // Each renderer after the fixture's reads the variable as it is when it is created, and saves
  // its cache when it goes (endRenderer).
  endRenderer(session);
  ASSERT_TRUE(startRenderer(session).ok());
  EXPECT_FALSE(renderer.pipelineCache.loaded);
  endRenderer(session);
  ASSERT_TRUE(fs::exists(file));
  EXPECT_GE(fs::file_size(file), sizeof(VkPipelineCacheHeaderVersionOne));
  ASSERT_TRUE(startRenderer(session).ok());
  EXPECT_TRUE(renderer.pipelineCache.loaded) << "a cache written for this device was not taken";
  endRenderer(session);
  std::ofstream(file, std::ios::binary) << std::string(64, '\x5a'); // not a pipeline cache
  ASSERT_TRUE(startRenderer(session).ok());
  EXPECT_FALSE(renderer.pipelineCache.loaded) << "a foreign cache file was handed to the driver";
  Scene s = baseScene(16);
  s.objects.push_back(sphereObject(8, 4));
  render(s);
  endRenderer(session);
  ::unsetenv("SHADELAB_PIPELINE_CACHE");
}

TEST_F(GpuTest, EmptySceneIsBackgroundWithZeroCoverage) {
  Scene s = baseScene(32);
  const ImageF img = render(s);
  for (const glm::vec4 &p : img.pixels) ASSERT_EQ(p, glm::vec4(s.output.background, 0.0f));
}

TEST_F(GpuTest, TimestampsMeasureAFrame) {
  Scene s = baseScene(64);
  s.objects.push_back(sphereObject());
  s.lights = {light("point")};
  useScene(session, s);
  useTarget(session, {64, 64}, ColorFormat::Float32);
  const FrameTiming t = renderFrame(renderer, session.scene, s, session.target);
  EXPECT_GT(t.gpuMs, 0.0);
  EXPECT_GE(t.cpuMs, t.gpuMs * 0.5);
  if (context.hasPipelineStatistics) {
    ASSERT_TRUE(t.statistics.has_value());
    EXPECT_GT(t.statistics->fragmentInvocations, 100u);
    EXPECT_GE(t.statistics->vertexInvocations, 3u);
  }
}

// A mesh that several objects draw (a glTF mesh under several nodes) is uploaded once and drawn
// with each object's transform and method; the image equals the one drawn from a copy per object,
// bit for bit, in all three methods (flat lights each object's faces where it stands).
TEST_F(GpuTest, ASharedMeshIsUploadedOnceAndDrawnPerObject) {
  Scene s = baseScene(160);
  s.meshes.push_back(buildMesh(sphereObject(16, 8).mesh));
  const Mesh &mesh = s.meshes[0];
  for (int i = 0; i < 3; ++i) {
    Object o;
    o.mesh.type = MeshType::Triangles;
    o.mesh.meshIndex = 0;
    o.transform.position = {-1.2f + 1.2f * float(i), 0.0f, 0.0f};
    o.transform.scale = glm::vec3(0.5f);
    o.shading = kAllShadingMethods[i];
    s.objects.push_back(o);
  }
  s.lights = {ambientLight(), light("point"), light("directional")};
  const ImageF shared = render(s);
  EXPECT_EQ(session.scene.vertices.size, mesh.vertices.size() * sizeof(Vertex));
  EXPECT_EQ(session.scene.indices.size, mesh.indices.size() * 4);
  EXPECT_EQ(session.scene.faces.size, mesh.triangleCount() * sizeof(gpu::GpuFace));
  EXPECT_EQ(session.scene.faceColors.size, 3 * mesh.triangleCount() * sizeof(glm::vec4));
  const std::vector<Mesh> copies(3, mesh);
  const ImageF copied = render(s, {}, ColorFormat::Float32, &copies);
  EXPECT_EQ(session.scene.vertices.size, 3 * mesh.vertices.size() * sizeof(Vertex));
  ASSERT_EQ(shared.pixels.size(), copied.pixels.size());
  std::size_t covered = 0, differ = 0;
  for (std::size_t i = 0; i < shared.pixels.size(); ++i) {
    covered += shared.pixels[i].a > 0.5f;
    differ += shared.pixels[i] != copied.pixels[i];
  }
  EXPECT_GT(covered, 1000u);
  EXPECT_EQ(differ, 0u);
}

} // namespace
} // namespace sl::test
