// The exact reference (engine/reference/exact_reference.h) against values worked out by hand:
// the lecture example, closed-form lights at hit points computed independently, exact coverage
// and silhouettes, analytic normals (cube faces, ellipsoid), every primitive against a finely
// tessellated raster reference, culling from inside, the depth range, supersampling and
// determinism across thread counts.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include "image/metrics.h"
#include "reference/exact_reference.h"
#include "reference/raster_reference.h"
#include "shading/lighting.h"
#include "io/scene_loader.h"
#include "scene/transform.h"
#include "shading/pack.h"

namespace sl {
namespace {

using glm::dvec3;

Scene emptyScene(glm::vec3 eye, glm::vec3 target, std::uint32_t width, std::uint32_t height,
                 glm::vec3 up = {0, 1, 0}) {
  Scene scene;
  scene.camera.position = eye;
  scene.camera.target = target;
  scene.camera.up = up;
  scene.output.width = width;
  scene.output.height = height;
  return scene;
}

Material material(glm::vec3 ka, glm::vec3 kd, glm::vec3 ks = glm::vec3(0), float shininess = 32) {
  Material m;
  m.ambient = ka;
  m.diffuse = kd;
  m.specular = ks;
  m.shininess = shininess;
  return m;
}

Object object(MeshDesc mesh, Transform transform = {}, std::uint32_t materialIndex = 0) {
  Object o;
  o.mesh = mesh;
  o.material = materialIndex;
  o.transform = transform;
  return o;
}

Transform at(glm::vec3 position, glm::vec3 rotationDegrees = glm::vec3(0),
             glm::vec3 scale = glm::vec3(1)) {
  Transform t;
  t.position = position;
  t.rotationDegrees = rotationDegrees;
  t.scale = scale;
  return t;
}

MeshDesc mesh(MeshType type) {
  MeshDesc d;
  d.type = type;
  return d;
}

MeshDesc sphere(float radius = 1.0f) {
  MeshDesc d = mesh(MeshType::Sphere);
  d.radius = radius;
  return d;
}

MeshDesc plane(glm::vec2 size) {
  MeshDesc d = mesh(MeshType::Plane);
  d.planeSize = size;
  return d;
}

MeshDesc cube(float size) {
  MeshDesc d = mesh(MeshType::Cube);
  d.size = size;
  return d;
}

MeshDesc torus(float ring, float tube) {
  MeshDesc d = mesh(MeshType::Torus);
  d.radius = ring;
  d.tube = tube;
  return d;
}

Light directional(glm::vec3 direction, glm::vec3 diffuse, glm::vec3 specular = glm::vec3(0)) {
  Light l;
  l.type = LightType::Directional;
  l.direction = glm::normalize(direction);
  l.diffuse = diffuse;
  l.specular = specular;
  return l;
}

Light point(glm::vec3 position, glm::vec3 diffuse, glm::vec3 specular = glm::vec3(0),
            glm::vec3 attenuation = {1, 0, 0}) {
  Light l;
  l.type = LightType::Point;
  l.position = position;
  l.diffuse = diffuse;
  l.specular = specular;
  l.attenuation = attenuation;
  return l;
}

Light ambient(glm::vec3 colour) {
  Light l;
  l.type = LightType::Ambient;
  l.ambient = colour;
  return l;
}

ImageF render(const Scene &scene, std::uint32_t samplesPerAxis = 1, unsigned threads = 0) {
  ExactReferenceOptions options;
  options.samplesPerAxis = samplesPerAxis;
  options.threads = threads;
  return renderExactReference(scene, options).image;
}

bool covered(const glm::vec4 &p) { return p.a == 1.0f; }

std::size_t coveredCount(const ImageF &image) {
  std::size_t n = 0;
  for (const glm::vec4 &p : image.pixels) n += covered(p);
  return n;
}

bool allFiniteAndNonNegative(const ImageF &image) {
  for (const glm::vec4 &p : image.pixels)
    for (int c = 0; c < 4; ++c)
      if (!std::isfinite(p[c]) || p[c] < 0.0f) return false;
  return true;
}

// The camera ray through framebuffer position (fx, fy), from the near plane (t = 0) to the far
// plane (t = 1), unprojected with the inverse of the float matrices the GPU gets.
struct TestRay {
  dvec3 origin, direction;
};

TestRay cameraRay(const Scene &scene, double fx, double fy) {
  const float aspect = float(scene.output.width) / float(scene.output.height);
  const glm::dmat4 inv =
      glm::inverse(glm::dmat4(projectionMatrix(scene.camera, aspect) * viewMatrix(scene.camera)));
  const double x = fx / scene.output.width * 2.0 - 1.0, y = fy / scene.output.height * 2.0 - 1.0;
  const glm::dvec4 n = inv * glm::dvec4(x, y, 0.0, 1.0), f = inv * glm::dvec4(x, y, 1.0, 1.0);
  const dvec3 a = dvec3(n) / n.w, b = dvec3(f) / f.w;
  return {a, b - a};
}

TestRay pixelRay(const Scene &scene, int px, int py) {
  return cameraRay(scene, px + 0.5, py + 0.5);
}

dvec3 onPlaneY(const TestRay &ray, double planeY) {
  return ray.origin + (planeY - ray.origin.y) / ray.direction.y * ray.direction;
}

// The pixel whose area contains world point p.
glm::ivec2 pixelOf(const Scene &scene, const dvec3 &p) {
  const float aspect = float(scene.output.width) / float(scene.output.height);
  const glm::dvec4 clip =
      glm::dmat4(projectionMatrix(scene.camera, aspect) * viewMatrix(scene.camera)) *
      glm::dvec4(p, 1.0);
  const double x = (clip.x / clip.w * 0.5 + 0.5) * scene.output.width;
  const double y = (clip.y / clip.w * 0.5 + 0.5) * scene.output.height;
  return {int(std::floor(x)), int(std::floor(y))};
}

// Three directional lights, one per colour channel, arriving from l_r, l_g, l_b: with kd = 1 and
// ka = ks = 0, pixel channel c is max(n·l_c, 0), which pins down the normal.
void addNormalProbeLights(Scene &scene, const dvec3 (&l)[3]) {
  const glm::vec3 colours[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int c = 0; c < 3; ++c) scene.lights.push_back(directional(-glm::vec3(l[c]), colours[c]));
  scene.materials.push_back(material(glm::vec3(0), glm::vec3(1)));
}

// What addNormalProbeLights gives for unit normal n, with l as the loader and packFrame store it.
dvec3 probeColour(const Scene &scene, const dvec3 &n) {
  dvec3 c;
  for (int i = 0; i < 3; ++i) c[i] = std::max(glm::dot(n, -dvec3(scene.lights[i].direction)), 0.0);
  return c;
}

// The lecture's worked example: every covered pixel is kd·Id·(n·l) = (0.353553, 0.212132, 0).
TEST(ExactReference, LectureExample) {
  Result<Scene> scene =
      loadSceneFile(std::string(SHADELAB_SOURCE_DIR) + "/data/scenes/lecture_example.json");
  ASSERT_TRUE(scene) << scene.error().message;
  const ImageF image = render(*scene);
  ASSERT_EQ(image.width, 256u);
  EXPECT_EQ(coveredCount(image), image.pixels.size()); // the plane fills the view
  for (const glm::vec4 &p : image.pixels) {
    EXPECT_NEAR(p.r, 0.353553, 1e-6);
    EXPECT_NEAR(p.g, 0.212132, 1e-6);
    EXPECT_EQ(p.b, 0.0f);
  }
}

// A unit sphere five units in front of the camera, lit head-on (ambient plus a directional light
// travelling along the view axis).
Scene headOnSphere(std::uint32_t size, glm::vec3 ka, glm::vec3 kd, glm::vec3 ks, float shininess,
                   glm::vec3 ia, glm::vec3 id, glm::vec3 is) {
  Scene scene = emptyScene({0, 0, 5}, {0, 0, 0}, size, size);
  scene.materials.push_back(material(ka, kd, ks, shininess));
  scene.lights.push_back(ambient(ia));
  scene.lights.push_back(directional({0, 0, -1}, id, is));
  scene.objects.push_back(object(sphere()));
  return scene;
}

const glm::vec3 kKa{0.1f, 0.2f, 0.3f}, kKd{0.5f, 0.4f, 0.3f}, kKs{0.3f, 0.35f, 0.4f};
const glm::vec3 kIa{0.2f, 0.25f, 0.3f}, kId{0.8f, 0.7f, 0.6f}, kIs{1.0f, 0.9f, 1.0f};
constexpr float kShininess = 10.0f;

// At the pole n = l = o and r·o = 1: the peak is ka·Ia + kd·Id + ks·Is. No pixel centre of an even
// image lies on the axis; at 512² the nearest is 0.005 units off the pole, which costs < 1e-3.
TEST(ExactReference, HeadOnSpherePeaksAtTheSumOfTerms) {
  const Scene scene = headOnSphere(512, kKa, kKd, kKs, kShininess, kIa, kId, kIs);
  const ImageF image = render(scene);
  glm::vec4 brightest(0.0f);
  for (const glm::vec4 &p : image.pixels)
    if (p.r + p.g + p.b > brightest.r + brightest.g + brightest.b) brightest = p;
  const glm::dvec3 peak =
      dvec3(kKa) * dvec3(kIa) + dvec3(kKd) * dvec3(kId) + dvec3(kKs) * dvec3(kIs);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(brightest[c], peak[c], 1e-3);
    EXPECT_LE(brightest[c], peak[c] + 1e-6); // nothing above the analytic bound
  }
}

// The centre pixel of a 256² image, from scratch: the camera basis from the field of view, the
// ray–sphere intersection and the Phong model written out.
TEST(ExactReference, HeadOnSphereCentrePixelMatchesHandComputedHit) {
  constexpr std::uint32_t kSize = 256;
  const Scene scene = headOnSphere(kSize, kKa, kKd, kKs, kShininess, kIa, kId, kIs);
  const ImageF image = render(scene);

  // Pixel (128, 128) has its centre half a pixel right and below the axis; framebuffer y is down,
  // view-space y up.
  const double tanHalf = std::tan(glm::radians(22.5));
  const double ndc = (128.5 / kSize) * 2.0 - 1.0;
  const dvec3 eye(0, 0, 5), d = glm::normalize(dvec3(ndc * tanHalf, -ndc * tanHalf, -1.0));
  const double b = glm::dot(eye, d), c = glm::dot(eye, eye) - 1.0;
  const dvec3 p = eye + (-b - std::sqrt(b * b - c)) * d;
  const dvec3 n = p, l(0, 0, 1), o = glm::normalize(eye - p);
  const dvec3 r = 2.0 * glm::dot(n, l) * n - l;
  const dvec3 expected = dvec3(kKa) * dvec3(kIa) + dvec3(kKd) * dvec3(kId) * glm::dot(n, l) +
                         dvec3(kKs) * dvec3(kIs) * std::pow(glm::dot(r, o), double(kShininess));
  const glm::vec4 got = image.at(128, 128);
  ASSERT_TRUE(covered(got));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], expected[k], 1e-6);
}

// f·kd·Id·(n·l) on a plane, at points seen through known pixels. The output is float, so "equal
// to the double result" means within its rounding (~6e-8 relative) plus 1e-9.
TEST(ExactReference, PointLightAttenuationOnPlane) {
  Scene scene = emptyScene({0, 5, 0}, {0, 0, 0}, 101, 101, {0, 0, -1});
  const glm::vec3 kd{0.8f, 0.6f, 0.4f}, id{1.0f, 0.9f, 0.8f}, lightPos{1.0f, 2.0f, 0.5f};
  const glm::vec3 abc{1.0f, 0.5f, 0.25f};
  scene.materials.push_back(material(glm::vec3(0), kd));
  scene.lights.push_back(point(lightPos, id, glm::vec3(0), abc));
  scene.objects.push_back(object(plane({20, 20})));
  const ImageF image = render(scene);

  const auto closedForm = [&](const dvec3 &p, int c) {
    const dvec3 toLight = dvec3(lightPos) - p;
    const double d = glm::length(toLight);
    const double f = 1.0 / (abc.x + abc.y * d + abc.z * d * d);
    return f * kd[c] * id[c] * (toLight.y / d); // n = +y
  };
  // The centre pixel of an odd image looks straight down: at the origin, d = √5.25.
  const dvec3 centre = onPlaneY(pixelRay(scene, 50, 50), 0.0);
  EXPECT_LT(glm::length(centre), 1e-6);
  for (int c = 0; c < 3; ++c) {
    const double d = std::sqrt(5.25);
    EXPECT_NEAR(image.at(50, 50)[c], kd[c] * id[c] * (2.0 / d) / (1.0 + 0.5 * d + 0.25 * 5.25),
                1e-6);
  }
  for (auto [px, py] : {std::pair{50, 50}, std::pair{10, 80}, std::pair{90, 20}, std::pair{0, 0}}) {
    SCOPED_TRACE(testing::Message() << "pixel " << px << ", " << py);
    const glm::vec4 got = image.at(px, py);
    ASSERT_TRUE(covered(got));
    const dvec3 p = onPlaneY(pixelRay(scene, px, py), 0.0);
    for (int c = 0; c < 3; ++c) {
      const double expected = closedForm(p, c);
      EXPECT_LE(std::abs(got[c] - expected), 6e-8 * expected + 1e-9 * expected);
    }
  }
}

// A spot straight down onto a plane: pixels whose point is inside the cone by the smallest margin
// get the full diffuse term, those just outside get exactly nothing.
TEST(ExactReference, SpotCutoffEdge) {
  constexpr int kSize = 201;
  Scene scene = emptyScene({0, 5, 0}, {0, 0, 0}, kSize, kSize, {0, 0, -1});
  scene.materials.push_back(material(glm::vec3(0), glm::vec3(1)));
  Light spot;
  spot.type = LightType::Spot;
  spot.position = {0.0f, 2.0f, 0.0f};
  spot.direction = {0.0f, -1.0f, 0.0f};
  spot.diffuse = glm::vec3(1.0f);
  spot.cutoffDegrees = 30.0f;
  scene.lights.push_back(spot);
  scene.objects.push_back(object(plane({20, 20})));
  const ImageF image = render(scene);

  const double cosCutoff = double(float(std::cos(glm::radians(30.0)))); // what packLight stores
  const double pixelWidth = 0.01;                                       // in cos units, generous
  int justInside = 0, justOutside = 0;
  for (int py = 0; py < kSize; ++py) {
    for (int px = 0; px < kSize; ++px) {
      const dvec3 p = onPlaneY(pixelRay(scene, px, py), 0.0);
      const dvec3 toLight = dvec3(spot.position) - p;
      const double d = glm::length(toLight), spotDot = glm::dot(-toLight / d, dvec3(0, -1, 0));
      const glm::vec4 got = image.at(px, py);
      if (spotDot > cosCutoff + 1e-9) {
        EXPECT_NEAR(got.r, toLight.y / d, 1e-6) << px << ", " << py;
        justInside += spotDot < cosCutoff + pixelWidth;
      } else if (spotDot < cosCutoff - 1e-9) {
        EXPECT_EQ(got.r, 0.0f) << px << ", " << py;
        justOutside += spotDot > cosCutoff - pixelWidth;
      }
    }
  }
  EXPECT_GT(justInside, 20);
  EXPECT_GT(justOutside, 20);
}

// A sphere of radius r at distance D on the axis subtends a cone of half-angle asin(r/D): its
// image is a disc of radius tan(asin(r/D))/tan(fov/2) half-heights.
TEST(ExactReference, SphereCoverageMatchesProjectedDisc) {
  constexpr std::uint32_t kSize = 256;
  Scene scene = emptyScene({0, 0, 0}, {0, 0, -1}, kSize, kSize);
  scene.camera.fovYDegrees = 40.0f;
  scene.materials.push_back(material(glm::vec3(1), glm::vec3(0)));
  scene.lights.push_back(ambient(glm::vec3(0.5f)));
  const double r = 1.0, distance = 6.0;
  scene.objects.push_back(object(sphere(float(r)), at({0, 0, -float(distance)})));
  const double tanBeta = r / std::sqrt(distance * distance - r * r);
  const double radiusPixels = tanBeta / std::tan(glm::radians(20.0)) * (kSize / 2.0);
  const double area = M_PI * radiusPixels * radiusPixels;

  const std::size_t n = coveredCount(render(scene));
  EXPECT_NEAR(double(n), area, 0.01 * area);

  // With 4×4 samples the summed coverage approximates the area more closely still.
  double alphaSum = 0.0;
  for (const glm::vec4 &p : render(scene, 4).pixels) alphaSum += p.a;
  EXPECT_NEAR(alphaSum, area, 0.002 * area);
}

// A pixel is covered exactly when its centre ray passes closer than r to the sphere's centre.
TEST(ExactReference, SilhouetteIsExactAtPixelCentres) {
  constexpr int kSize = 160;
  Scene scene = emptyScene({0.3f, 0.2f, 1.0f}, {0, 0, -5}, kSize, kSize);
  scene.materials.push_back(material(glm::vec3(1), glm::vec3(0)));
  scene.lights.push_back(ambient(glm::vec3(0.5f)));
  const dvec3 centre(0.8, -0.5, -5.0);
  const double r = 1.2;
  scene.objects.push_back(object(sphere(float(r)), at(glm::vec3(centre))));
  const ImageF image = render(scene);

  int nearSilhouette = 0;
  for (int py = 0; py < kSize; ++py) {
    for (int px = 0; px < kSize; ++px) {
      const TestRay ray = pixelRay(scene, px, py);
      const double dist =
          glm::length(glm::cross(centre - ray.origin, ray.direction)) / glm::length(ray.direction);
      if (std::abs(dist - r) < 1e-9) continue;
      EXPECT_EQ(covered(image.at(px, py)), dist < r) << px << ", " << py << ": " << dist - r;
      nearSilhouette += std::abs(dist - r) < 0.02;
    }
  }
  EXPECT_GT(nearSilhouette, 50);
}

// Every primitive at the origin, seen along −z with the light from the camera: the centre ray hits
// it, with the analytic normal there (n·l = 1, the cone's side 2/√5).
TEST(ExactReference, EveryPrimitiveHitsTheCentreFacingTheCamera) {
  struct Case {
    MeshDesc mesh;
    Transform transform;
    double ndotl;
  };
  MeshDesc cone = mesh(MeshType::Cone); // radius 1, height 2: side normal ∝ (0, 1, 2) towards +z
  std::vector<Case> cases = {
      {sphere(), {}, 1.0},
      {mesh(MeshType::Icosphere), {}, 1.0},
      {plane({2, 2}), at({0, 0, 0}, {90, 0, 0}), 1.0}, // +y turned to +z
      {cube(1.5f), {}, 1.0},
      {mesh(MeshType::Cylinder), {}, 1.0},
      {cone, {}, 2.0 / std::sqrt(5.0)},
      {torus(1.0f, 0.3f), {}, 1.0},
  };
  for (const Case &c : cases) {
    SCOPED_TRACE(toString(c.mesh.type));
    Scene scene = emptyScene({0, 0, 5}, {0, 0, 0}, 65, 65);
    scene.materials.push_back(material(glm::vec3(0), glm::vec3(0.5f)));
    scene.lights.push_back(directional({0, 0, -1}, glm::vec3(1)));
    scene.objects.push_back(object(c.mesh, c.transform));
    const ImageF image = render(scene);
    const glm::vec4 got = image.at(32, 32);
    ASSERT_TRUE(covered(got));
    EXPECT_NEAR(got.r, 0.5 * c.ndotl, 1e-6);
    EXPECT_TRUE(allFiniteAndNonNegative(image));
    EXPECT_FALSE(covered(image.at(0, 0)));
  }
}

// Straight down the axis onto a cone's apex, where its side has no normal: the apex is still
// hit (no hole in the middle), with the mean of the side normals, +y.
TEST(ExactReference, ConeApexSeenFromAbove) {
  Scene scene = emptyScene({0, 5, 0}, {0, 0, 0}, 65, 65, {0, 0, -1});
  scene.materials.push_back(material(glm::vec3(0), glm::vec3(0.5f)));
  scene.lights.push_back(directional({0, -1, 0}, glm::vec3(1)));
  for (float height : {2.0f, 0.7f}) {
    MeshDesc cone = mesh(MeshType::Cone);
    cone.height = height;
    scene.objects = {object(cone)};
    const ImageF image = render(scene);
    ASSERT_TRUE(covered(image.at(32, 32))) << height;
    EXPECT_NEAR(image.at(32, 32).r, 0.5, 1e-6);
    EXPECT_TRUE(allFiniteAndNonNegative(image));
  }
}

// A rotated cube lit by one directional light per channel along the world axes: each visible face
// shows max(R·n_face, 0) per channel, n_face its object-space axis.
TEST(ExactReference, CubeFacesHaveAnalyticNormals) {
  Scene scene = emptyScene({3, 4, 5}, {0, 0, 0}, 200, 200);
  addNormalProbeLights(scene, {dvec3(1, 0, 0), dvec3(0, 1, 0), dvec3(0, 0, 1)});
  const Transform transform = at({0, 0, 0}, {20, 30, 10});
  scene.objects.push_back(object(cube(1.0f), transform));
  const ImageF image = render(scene);

  const glm::dmat4 model(modelMatrix(transform));
  const glm::dmat3 rotation(model);
  int facesSeen = 0;
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {-1.0, 1.0}) {
      dvec3 faceNormal(0.0);
      faceNormal[axis] = sign;
      const dvec3 n = rotation * faceNormal;
      if (glm::dot(n, dvec3(scene.camera.position)) <= 0.1) continue; // not visible
      ++facesSeen;
      const dvec3 expected = probeColour(scene, n);
      // Points inside the face, well away from its edges.
      dvec3 u(0.0), v(0.0);
      u[(axis + 1) % 3] = 1.0;
      v[(axis + 2) % 3] = 1.0;
      for (dvec3 offset : {dvec3(0.0), 0.25 * u + 0.2 * v, -0.2 * u - 0.25 * v}) {
        const dvec3 p = dvec3(model * glm::dvec4(0.5 * faceNormal + offset, 1.0));
        const glm::ivec2 pixel = pixelOf(scene, p);
        const glm::vec4 got = image.at(pixel.x, pixel.y);
        ASSERT_TRUE(covered(got));
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], expected[c], 1e-6);
      }
    }
  }
  EXPECT_EQ(facesSeen, 3);
}

struct Stats {
  double meanAbs = 0;          // over every pixel and channel
  std::size_t coverageOff = 0; // pixels covered in one image only
};

Stats compare(const ImageF &a, const ImageF &b) {
  Stats s;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const glm::vec4 d = glm::abs(a.pixels[i] - b.pixels[i]);
    s.meanAbs += (d.r + d.g + d.b) / 3.0;
    s.coverageOff += covered(a.pixels[i]) != covered(b.pixels[i]);
  }
  s.meanAbs /= double(a.pixels.size());
  return s;
}

// Pixels whose 8-neighbourhood in `image` changes by more than `step` in a channel: depth edges
// inside a silhouette (the torus hiding its own far side) and creases (the cone's rim), where a
// sub-pixel difference in placement moves the step by a pixel.
std::vector<bool> stepPixels(const ImageF &image, float step) {
  std::vector<bool> out(image.pixels.size(), false);
  for (std::uint32_t y = 0; y < image.height; ++y)
    for (std::uint32_t x = 0; x < image.width; ++x)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = int(x) + dx, ny = int(y) + dy;
          if (nx < 0 || ny < 0 || nx >= int(image.width) || ny >= int(image.height)) continue;
          const glm::vec4 d = glm::abs(image.at(x, y) - image.at(nx, ny));
          if (std::max({d.r, d.g, d.b}) > step) out[std::size_t(y) * image.width + x] = true;
        }
  return out;
}

// The analytic surfaces against the same primitives tessellated finely and rasterised (Phong):
// the two may differ only by the tessellation, so intersection, normals and culling agree.
TEST(ExactReference, MatchesFinelyTessellatedRasterReference) {
  MeshDesc cylinder = mesh(MeshType::Cylinder), cone = mesh(MeshType::Cone);
  cylinder.height = cone.height = 1.5f;
  std::vector<MeshDesc> meshes = {sphere(),          cylinder,   cone,
                                  torus(0.8f, 0.3f), cube(1.3f), plane({2.5f, 2})};
  for (MeshDesc m : meshes) {
    SCOPED_TRACE(toString(m.type));
    m.segments = 512;
    m.rings = 256;
    Scene scene = emptyScene({2.2f, 1.8f, 3.5f}, {0, 0, 0}, 160, 160);
    scene.output.background = {0.05f, 0.1f, 0.15f};
    scene.materials.push_back(material(glm::vec3(0.2f), {0.6f, 0.5f, 0.4f}, glm::vec3(0.4f), 16));
    scene.lights.push_back(ambient(glm::vec3(0.1f)));
    scene.lights.push_back(directional({-0.5f, -1, -0.7f}, glm::vec3(0.6f), glm::vec3(0.5f)));
    scene.lights.push_back(point({2, 3, 2}, glm::vec3(0.5f), glm::vec3(0.5f), {1, 0.1f, 0.02f}));
    scene.objects.push_back(object(m, at({0, 0, 0}, {10, -20, 5})));

    const ImageF exact = render(scene);
    RasterReferenceOptions options;
    options.shading = ShadingMethod::Phong;
    const ImageF raster = renderRasterReference(scene, options);
    const Stats s = compare(exact, raster);
    EXPECT_GT(coveredCount(exact), 2000u);
    // Seen: mean 1e-7 (cube, plane) to 5e-5 (cone), at most 1 pixel of coverage apart.
    EXPECT_LT(s.meanAbs, 1e-3);
    // The largest difference inside the silhouettes, away from steps (a pixel of either image's
    // edge and of every step in the exact image left out).
    const std::vector<bool> steps = stepPixels(exact, 0.1f);
    Result<ImageMetrics> inside = compareImages(
        exact, raster,
        {.mask = CompareMask::BothCovered, .edges = EdgeMargin::AroundEither, .exclude = &steps});
    ASSERT_TRUE(inside.ok());
    std::printf("%s: mean %.3g, max %.3g at (%u, %u) over %zu interior pixels (%zu left out)\n",
                toString(m.type), s.meanAbs, inside->maxAbs, inside->worstX, inside->worstY,
                inside->compared, inside->excluded);
    // Seen (max): 2.7e-4 (torus), 9.9e-5 (sphere) and less, but 4.0e-3 for the cone: 2× those.
    EXPECT_LT(inside->maxAbs, m.type == MeshType::Cone ? 8e-3 : 5.5e-4);
    EXPECT_LE(s.coverageOff, 8u);
    EXPECT_TRUE(allFiniteAndNonNegative(exact));
  }
}

// HARDCASES "non-uniform scale": a unit sphere scaled (4, 1, 1/4) is the ellipsoid
// x²/16 + y² + 16z² = 1, whose normal is ∝ (x/16, y, 16z). The hit is computed here in the
// ellipsoid's own terms, with no matrices; the normal pinned by three coloured lights.
TEST(ExactReference, NonUniformScaleGivesEllipsoidNormals) {
  constexpr int kSize = 200;
  Scene scene = emptyScene({3, 2, 4}, {0, 0, 0}, kSize, kSize);
  const dvec3 view = glm::normalize(dvec3(3, 2, 4));
  addNormalProbeLights(scene, {glm::normalize(view + dvec3(0.4, 0, 0)),
                               glm::normalize(view + dvec3(0, 0.4, 0)),
                               glm::normalize(view + dvec3(0, 0, 0.4))});
  const dvec3 axes(4.0, 1.0, 0.25);
  scene.objects.push_back(object(sphere(), at({0, 0, 0}, {0, 0, 0}, glm::vec3(axes))));
  const ImageF image = render(scene);

  int checked = 0;
  double naiveError = 0.0; // what normalize(M·n) (no inverse-transpose) would be off by
  for (int py = 0; py < kSize; ++py) {
    for (int px = 0; px < kSize; ++px) {
      const TestRay ray = pixelRay(scene, px, py);
      const dvec3 o = ray.origin / axes, d = ray.direction / axes;
      const double a = glm::dot(d, d), b = glm::dot(o, d), c = glm::dot(o, o) - 1.0;
      const double disc = b * b - a * c;
      if (disc <= 0.0) continue;
      const dvec3 p = ray.origin + (-b - std::sqrt(disc)) / a * ray.direction;
      const dvec3 n = glm::normalize(p / (axes * axes));
      if (glm::dot(n, glm::normalize(ray.origin - p)) < 0.05) continue; // off the rim
      const glm::vec4 got = image.at(px, py);
      ASSERT_TRUE(covered(got)) << px << ", " << py;
      const dvec3 expected = probeColour(scene, n), naive = probeColour(scene, glm::normalize(p));
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(got[k], expected[k], 1e-5) << px << ", " << py;
        naiveError = std::max(naiveError, std::abs(got[k] - naive[k]));
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
  EXPECT_GT(naiveError, 0.1); // the test would catch the naive normal
}

// HARDCASES "mirrored transform": a scene and its mirror image in x (objects, with scale x
// negated, and lights) render as mirror images, so mirrored objects show their outside, lit as
// they should be.
TEST(ExactReference, MirroredSceneIsTheFlippedImage) {
  constexpr int kWidth = 160, kHeight = 120;
  const auto build = [&](bool mirrored) {
    const float s = mirrored ? -1.0f : 1.0f;
    Scene scene = emptyScene({0, 0.5f, 5}, {0, 0, 0}, kWidth, kHeight);
    scene.materials.push_back(material(glm::vec3(0.1f), {0.6f, 0.4f, 0.3f}, glm::vec3(0.5f), 20));
    scene.lights.push_back(ambient(glm::vec3(0.2f)));
    scene.lights.push_back(directional({-0.6f * s, -0.5f, -0.6f}, glm::vec3(0.6f), glm::vec3(1)));
    scene.lights.push_back(point({2 * s, 1, 2}, glm::vec3(0.5f), glm::vec3(0.5f)));
    // Mirroring x conjugates rotations about y and z to their negatives.
    scene.objects.push_back(object(sphere(0.8f), at({1.2f * s, 0, 0}, {0, 0, 0}, {s, 1, 1})));
    scene.objects.push_back(object(mesh(MeshType::Cone),
                                   at({-1.3f * s, 0.2f, -0.5f}, {15, 25 * s, 30 * s}, {s, 1, 1})));
    scene.objects.push_back(
        object(cube(0.9f), at({0.1f * s, -1.2f, 0.5f}, {10, 35 * s, 0}, {0.8f * s, 1, 1.2f})));
    return scene;
  };
  const ImageF plain = render(build(false)), mirrored = render(build(true));
  EXPECT_GT(coveredCount(plain), 3000u);
  std::size_t coverageOff = 0;
  float colourOff = 0.0f;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const glm::vec4 a = plain.at(x, y), b = mirrored.at(kWidth - 1 - x, y);
      if (covered(a) != covered(b)) {
        ++coverageOff;
        continue;
      }
      const glm::vec4 d = glm::abs(a - b);
      colourOff = std::max({colourOff, d.r, d.g, d.b});
    }
  }
  EXPECT_LE(coverageOff, 2u); // only a silhouette through a pixel centre could differ
  EXPECT_LT(colourOff, 1e-5f);
}

// Seen from inside, every face of a closed primitive is a back face: it vanishes, and what lies
// beyond it shows. Inside a torus's tube, the far side of the ring is seen from outside again.
TEST(ExactReference, CameraInsideClosedPrimitiveSeesNothingOfIt) {
  Scene scene = emptyScene({0, 0, 0}, {0, 0, -1}, 65, 65); // pixel (32, 32) looks along the axis
  scene.materials.push_back(material(glm::vec3(1), glm::vec3(0)));
  scene.materials.push_back(material(glm::vec3(0.5f), glm::vec3(0)));
  scene.lights.push_back(ambient(glm::vec3(1)));
  scene.objects.push_back(object(sphere(2.0f)));
  EXPECT_EQ(coveredCount(render(scene)), 0u);

  scene.objects.push_back(object(sphere(0.5f), at({0, 0, -5}), 1));
  ImageF image = render(scene);
  EXPECT_EQ(image.at(32, 32), glm::vec4(0.5f, 0.5f, 0.5f, 1.0f)); // the small sphere, beyond

  scene.objects = {object(cube(4.0f))};
  EXPECT_EQ(coveredCount(render(scene)), 0u);
  scene.objects = {object(mesh(MeshType::Cylinder))};
  EXPECT_EQ(coveredCount(render(scene)), 0u);
  scene.objects = {object(mesh(MeshType::Cone), at({0, 0.5f, 0}))};
  EXPECT_EQ(coveredCount(render(scene)), 0u);

  // In the tube at (1, 0, 0), looking along the ring's diameter towards −x: the near tube wall is
  // culled, the far one (x = −0.7, facing +x) shows.
  scene.camera.position = {1, 0, 0};
  scene.camera.target = {-1, 0, 0};
  scene.materials[0] = material(glm::vec3(0), glm::vec3(1));
  scene.lights = {directional({-1, 0, 0}, glm::vec3(1))};
  scene.objects = {object(torus(1.0f, 0.3f))};
  image = render(scene);
  EXPECT_TRUE(covered(image.at(32, 32)));
  EXPECT_NEAR(image.at(32, 32).r, 1.0, 1e-6); // n = +x = l
}

// Only surfaces between the near and far planes show, as the GPU's depth range.
TEST(ExactReference, NothingOutsideTheDepthRange) {
  Scene scene = emptyScene({0, 0, 0}, {0, 0, -1}, 64, 64);
  scene.camera.nearPlane = 1.0f;
  scene.camera.farPlane = 10.0f;
  scene.materials.push_back(material(glm::vec3(1), glm::vec3(0)));
  scene.lights.push_back(ambient(glm::vec3(1)));
  scene.objects.push_back(object(sphere(1.0f), at({0, 0, -20})));
  EXPECT_EQ(coveredCount(render(scene)), 0u);
  // Front at z = −9.5: inside the range.
  scene.objects[0].transform.position = {0, 0, -10.5f};
  EXPECT_TRUE(covered(render(scene).at(32, 32)));
  // Front at z = −0.7, before the near plane: clipped, and the back is culled.
  scene.objects[0].transform.position = {0, 0, -1.7f};
  EXPECT_FALSE(covered(render(scene).at(32, 32)));
}

// 4×4 samples: the silhouette gets fractional coverage in steps of 1/16.
TEST(ExactReference, SupersamplingGivesFractionalCoverage) {
  Scene scene = emptyScene({0, 0, 4}, {0, 0, 0}, 64, 64);
  scene.output.background = {0.2f, 0.3f, 0.4f};
  scene.materials.push_back(material(glm::vec3(1), glm::vec3(0)));
  scene.lights.push_back(ambient(glm::vec3(0.8f)));
  scene.objects.push_back(object(sphere()));
  const ImageF image = render(scene, 4);
  std::size_t fractional = 0;
  for (const glm::vec4 &p : image.pixels) {
    const float sixteenths = p.a * 16.0f;
    EXPECT_EQ(sixteenths, std::round(sixteenths));
    if (p.a > 0.0f && p.a < 1.0f) {
      ++fractional;
      // The mean of the object's and the background's colours, weighted by coverage.
      EXPECT_NEAR(p.r, p.a * 0.8f + (1 - p.a) * 0.2f, 1e-6);
    }
  }
  EXPECT_GT(fractional, 40u);
}

// The lecture's plane has one colour everywhere: averaging 16 samples must give that colour.
TEST(ExactReference, SupersamplingKeepsFlatInteriorColour) {
  Result<Scene> scene =
      loadSceneFile(std::string(SHADELAB_SOURCE_DIR) + "/data/scenes/lecture_example.json");
  ASSERT_TRUE(scene) << scene.error().message;
  scene->output.width = scene->output.height = 64;
  const ImageF one = render(*scene, 1), sixteen = render(*scene, 4);
  for (std::size_t i = 0; i < one.pixels.size(); ++i) {
    EXPECT_EQ(sixteen.pixels[i].a, 1.0f);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(sixteen.pixels[i][c], one.pixels[i][c], 1e-7);
  }
}

TEST(ExactReference, SameImageForAnyThreadCount) {
  Result<Scene> scene =
      loadSceneFile(std::string(SHADELAB_SOURCE_DIR) + "/data/scenes/default.json");
  ASSERT_TRUE(scene) << scene.error().message;
  scene->output.width = 240;
  scene->output.height = 100;
  const ImageF one = render(*scene, 2, 1), two = render(*scene, 2, 2), five = render(*scene, 2, 5);
  ASSERT_EQ(one.pixels.size(), two.pixels.size());
  EXPECT_EQ(
      std::memcmp(one.pixels.data(), two.pixels.data(), one.pixels.size() * sizeof(glm::vec4)), 0);
  EXPECT_EQ(
      std::memcmp(one.pixels.data(), five.pixels.data(), one.pixels.size() * sizeof(glm::vec4)), 0);
  EXPECT_TRUE(allFiniteAndNonNegative(one));
  EXPECT_GT(coveredCount(one), 0u);
  EXPECT_LT(coveredCount(one), one.pixels.size());
}

TEST(ExactReference, OptionsOverrideSizeAndReportTime) {
  Scene scene = emptyScene({0, 0, 4}, {0, 0, 0}, 64, 48);
  scene.materials.push_back(material(glm::vec3(1), glm::vec3(0)));
  scene.lights.push_back(ambient(glm::vec3(0.5f)));
  scene.objects.push_back(object(sphere()));
  ExactReferenceOptions options;
  options.width = 30;
  options.height = 20;
  const ExactReferenceResult result = renderExactReference(scene, options);
  EXPECT_EQ(result.image.width, 30u);
  EXPECT_EQ(result.image.height, 20u);
  EXPECT_EQ(result.image.pixels.size(), 600u);
  EXPECT_GT(result.seconds, 0.0);
  EXPECT_EQ(result.image.at(0, 0), glm::vec4(scene.output.background, 0.0f));
}

// The shaders raise an integer α by repeated squaring (lighting.h powInteger) instead of pow;
// compiledShininess says which α take that path.
TEST(SpecularPower, IntegerShininessIsRepeatedSquaringWithinFewUlps) {
  using shading::compiledShininess, shading::powInteger;
  EXPECT_EQ(compiledShininess(0.0f), 0u);
  EXPECT_EQ(compiledShininess(32.0f), 32u);
  EXPECT_EQ(compiledShininess(255.0f), 255u);
  EXPECT_EQ(compiledShininess(32.5f), gpu::kShininessAtRunTime);
  EXPECT_EQ(compiledShininess(256.0f), gpu::kShininessAtRunTime);
  EXPECT_EQ(compiledShininess(-1.0f), gpu::kShininessAtRunTime);
  EXPECT_EQ(compiledShininess(std::nanf("")), gpu::kShininessAtRunTime);
  double worst = 0.0;
  for (std::uint32_t e = 0; e <= 255; ++e)
    for (float b : {1e-3f, 0.1f, 0.5f, 0.9f, 0.99f, 0.999f, 1.0f}) {
      const double exact = std::pow(double(b), double(e));
      if (exact < 1e-30) continue; // below float's normal range: both flush towards 0
      worst = std::max(worst, std::abs(double(powInteger(b, e)) - exact) / exact);
    }
  // ≤ 2·log2(255) + 8 roundings of 2⁻²⁴ each, with room.
  EXPECT_LE(worst, 3e-6) << "relative error of b^e against double pow";
  // The model's guards still hold on the compiled path: base ≤ 0 gives 0, α = 0 gives 1.
  EXPECT_EQ(shading::specularPower(-0.5f, 8.0f, 8u), 0.0f);
  EXPECT_EQ(shading::specularPower(0.0f, 0.0f, 0u), 0.0f);
  EXPECT_EQ(shading::specularPower(0.3f, 0.0f, 0u), 1.0f);
  EXPECT_EQ(shading::specularPower(1.5f, 40.0f, 40u), 1.0f);
}

} // namespace
} // namespace sl
