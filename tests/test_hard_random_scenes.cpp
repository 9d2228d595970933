// The hard-case suite, randomised valid scenes: SHADELAB_FUZZ_SEED picks the seed; every scene
// must render finite, non-negative and within the analytic bound with every pipeline.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "hard_cases.h"
#include "scene/primitives.h"

namespace sl::test {
namespace {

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
  int failures = 0;
  std::size_t covered = 0, renders = 0;
  for (int i = 0; i < kScenes && failures < 3; ++i) {
    const std::string text = fuzzer.next(64);
    Result<Scene> scene = parseScene(text, fmt::format("fuzz-{}-{}.json", seed, i));
    ASSERT_TRUE(scene.ok()) << scene.error().message << "\n" << text;
    CheckOptions o;
    o.compare = false; // degenerate lights make the reference comparison meaningless at spots
    const CheckResult r = checkScene(session, *scene, o);
    // Gouraud's interpolation once made a pixel slightly negative in about 1 of 300 of these
    // scenes (found here; gouraud_steep_interpolation.json, fixed by gouraud.frag's clamp).
    bool passed = true;
    for (const MethodCheck &m : r.methods) {
      covered += m.scan.covered;
      ++renders;
      passed = passed && m.passed();
    }
    if (!passed) {
      ++failures;
      const std::filesystem::path path = testOutputDir() / fmt::format("fuzz_{}_{}.json", seed, i);
      std::ofstream(path) << text;
      ADD_FAILURE() << "seed " << seed << ", scene " << i << " (written to " << path.string()
                    << "):" << describeAll(r, o);
    }
  }
  std::printf("seed %u: %zu renders, %.0f covered pixels per render on average\n", seed, renders,
              double(covered) / double(std::max<std::size_t>(renders, 1)));
  EXPECT_GT(covered, renders * 64 * 64 / 20) << "the random scenes are mostly empty";
  if (failures) std::printf("rerun with SHADELAB_FUZZ_SEED=%u\n", seed);
}

} // namespace
} // namespace sl::test
