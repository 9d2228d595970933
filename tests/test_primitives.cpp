// Procedural meshes (scene/primitives.h) and mesh utilities (scene/mesh.h): topology, winding,
// analytic normals, UV seams, smooth normals and order-independent flat-shading faces.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <numbers>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "scene/mesh.h"
#include "scene/primitives.h"

namespace sl {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kUnitTolerance = 1e-5f;

// The direction a triangle must face, given its corners (object space).
using Outward =
    std::function<glm::vec3(const glm::vec3 &a, const glm::vec3 &b, const glm::vec3 &c)>;

// Convex meshes around the origin: every face plane has the origin behind it.
glm::vec3 awayFromOrigin(const glm::vec3 &a, const glm::vec3 &b, const glm::vec3 &c) {
  return a + b + c;
}

glm::vec3 up(const glm::vec3 &, const glm::vec3 &, const glm::vec3 &) { return {0, 1, 0}; }

struct UvLimits {
  float maxU = 1.0f;     // the icosphere's seam triangles run slightly past u = 1
  float maxUSpan = 1.0f; // for meshes wrapped around y, the widest triangle in u (seam check)
};

void expectUnit(const glm::vec3 &n, const std::string &what) {
  EXPECT_NEAR(glm::length(n), 1.0f, kUnitTolerance) << what;
}

// The checks every primitive must pass: valid indices, unit normals, front faces counter-clockwise
// seen from outside, UVs in range, no mirrored or collapsed triangle in UV space and, where the
// mesh wraps around, no triangle across the seam.
void checkMesh(const Mesh &mesh, const Outward &outward, UvLimits limits = {}) {
  ASSERT_EQ(mesh.indices.size() % 3, 0u);
  ASSERT_GT(mesh.indices.size(), 0u);
  for (std::uint32_t index : mesh.indices) ASSERT_LT(index, mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vertex &v = mesh.vertices[i];
    expectUnit(v.normal, "vertex " + std::to_string(i));
    EXPECT_GE(v.uv.x, 0.0f) << "vertex " << i;
    EXPECT_LE(v.uv.x, limits.maxU) << "vertex " << i;
    EXPECT_GE(v.uv.y, 0.0f) << "vertex " << i;
    EXPECT_LE(v.uv.y, 1.0f) << "vertex " << i;
  }
  int failures = 0;
  for (std::uint32_t t = 0; t < mesh.triangleCount() && failures < 10; ++t) {
    const Vertex &a = mesh.vertices[mesh.indices[3 * t]];
    const Vertex &b = mesh.vertices[mesh.indices[3 * t + 1]];
    const Vertex &c = mesh.vertices[mesh.indices[3 * t + 2]];
    const glm::vec3 n = glm::cross(b.position - a.position, c.position - a.position);
    const bool front = glm::dot(n, outward(a.position, b.position, c.position)) > 0.0f;
    const float uSpan = std::max({a.uv.x, b.uv.x, c.uv.x}) - std::min({a.uv.x, b.uv.x, c.uv.x});
    // u right and v down, as seen from outside: the UV triangle turns the other way.
    const glm::vec2 e0 = b.uv - a.uv, e1 = c.uv - a.uv;
    const float uvCross = e0.x * e1.y - e0.y * e1.x;
    EXPECT_TRUE(front) << "triangle " << t << " faces inwards or has no area";
    EXPECT_LE(uSpan, limits.maxUSpan) << "triangle " << t << " spans the seam";
    EXPECT_LT(uvCross, 0.0f) << "triangle " << t << " is mirrored or collapsed in UV";
    failures += !front + (uSpan > limits.maxUSpan) + (uvCross >= 0.0f);
  }
}

void expectNear(const glm::vec3 &actual, const glm::vec3 &expected, float tolerance,
                const std::string &what) {
  EXPECT_LE(glm::length(actual - expected), tolerance)
      << what << ": (" << actual.x << ", " << actual.y << ", " << actual.z << ") vs (" << expected.x
      << ", " << expected.y << ", " << expected.z << ")";
}

// Seam check for meshes that wrap only partly (cylinder and cone sides; their caps are planar):
// every triangle whose corners all pass `onSide` is at most one segment wide in u.
void expectSideSeamClosed(const Mesh &mesh, std::uint32_t segments,
                          const std::function<bool(const Vertex &)> &onSide) {
  for (std::uint32_t t = 0; t < mesh.triangleCount(); ++t) {
    const Vertex *v[3];
    for (int k = 0; k < 3; ++k) v[k] = &mesh.vertices[mesh.indices[3 * t + k]];
    if (!onSide(*v[0]) || !onSide(*v[1]) || !onSide(*v[2])) continue;
    const float uSpan = std::max({v[0]->uv.x, v[1]->uv.x, v[2]->uv.x}) -
                        std::min({v[0]->uv.x, v[1]->uv.x, v[2]->uv.x});
    EXPECT_LE(uSpan, 1.0f / segments + 1e-6f) << "triangle " << t << " spans the seam";
  }
}

float maxNormalError(const Mesh &a, const Mesh &b) {
  float worst = 0.0f;
  for (std::size_t i = 0; i < a.vertices.size(); ++i) {
    worst = std::max(worst, glm::length(a.vertices[i].normal - b.vertices[i].normal));
  }
  return worst;
}

// Every triangle's indices rotated by one place: (a, b, c) -> (b, c, a).
Mesh rotateIndices(Mesh mesh) {
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    std::rotate(mesh.indices.begin() + t, mesh.indices.begin() + t + 1,
                mesh.indices.begin() + t + 3);
  }
  return mesh;
}

// Two triangles covering the unit square in the XZ plane, facing +y (or −y when flipped).
Mesh quad(bool flipped) {
  Mesh mesh;
  const glm::vec3 n(0.0f, flipped ? -1.0f : 1.0f, 0.0f);
  mesh.vertices = {{{0, 0, 0}, n, {0, 0}},
                   {{0, 0, 1}, n, {0, 1}},
                   {{1, 0, 1}, n, {1, 1}},
                   {{1, 0, 0}, n, {1, 0}}};
  // The flipped copy also uses the other diagonal, so its face normals are computed from other
  // vertices and cancel only up to rounding.
  mesh.indices = flipped ? std::vector<std::uint32_t>{0, 3, 1, 1, 3, 2}
                         : std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3};
  return mesh;
}

void append(Mesh &to, const Mesh &from) {
  const auto base = std::uint32_t(to.vertices.size());
  to.vertices.insert(to.vertices.end(), from.vertices.begin(), from.vertices.end());
  for (std::uint32_t i : from.indices) to.indices.push_back(base + i);
}

// --- Procedural meshes -----------------------------------------------------------------------

TEST(Primitives, SphereTopologyWindingAndNormals) {
  for (auto [segments, rings] : {std::pair{3u, 2u}, std::pair{7u, 3u}, std::pair{32u, 16u}}) {
    SCOPED_TRACE(std::to_string(segments) + "x" + std::to_string(rings));
    const float r = 1.5f;
    const Mesh mesh = makeSphere(r, segments, rings);
    checkMesh(mesh, awayFromOrigin, {.maxUSpan = 1.0f / segments + 1e-6f});
    EXPECT_EQ(mesh.triangleCount(), 2 * segments * (rings - 1));
    EXPECT_EQ(mesh.vertices.size(), 2 * segments + (rings - 1) * (segments + 1));
    for (const Vertex &v : mesh.vertices) {
      expectNear(v.normal, v.position / r, kUnitTolerance, "normal vs position");
      const bool pole = v.uv.y == 0.0f || v.uv.y == 1.0f;
      if (pole) {
        EXPECT_EQ(v.position, glm::vec3(0.0f, v.uv.y == 0.0f ? r : -r, 0.0f));
        continue;
      }
      // The header's parametrisation: θ = πv from +y, φ = 2πu.
      const float theta = kPi * v.uv.y, phi = 2.0f * kPi * v.uv.x;
      const glm::vec3 expected(std::sin(theta) * std::cos(phi), std::cos(theta),
                               -std::sin(theta) * std::sin(phi));
      expectNear(v.position, r * expected, 1e-5f, "position vs uv");
    }
  }
}

TEST(Primitives, SpherePoleVerticesSitAtSegmentMiddles) {
  const std::uint32_t segments = 8;
  const Mesh mesh = makeSphere(1.0f, segments, 4);
  std::vector<float> topU;
  for (const Vertex &v : mesh.vertices) {
    if (v.uv.y == 0.0f) topU.push_back(v.uv.x);
  }
  ASSERT_EQ(topU.size(), segments);
  std::sort(topU.begin(), topU.end());
  for (std::uint32_t j = 0; j < segments; ++j) EXPECT_FLOAT_EQ(topU[j], (j + 0.5f) / segments);
}

TEST(Primitives, IcosphereTopologyWindingAndNormals) {
  for (std::uint32_t level : {0u, 1u, 3u}) {
    SCOPED_TRACE("level " + std::to_string(level));
    const float r = 2.0f;
    const Mesh mesh = makeIcosphere(r, level);
    checkMesh(mesh, awayFromOrigin, {.maxU = 1.1f + 1e-6f, .maxUSpan = 0.2f + 1e-6f});
    EXPECT_EQ(mesh.triangleCount(), 20u << (2 * level));
    for (const Vertex &v : mesh.vertices) {
      expectNear(v.normal, v.position / r, kUnitTolerance, "normal vs position");
      EXPECT_NEAR(glm::length(v.position), r, 1e-5f);
      EXPECT_NEAR(v.uv.y, std::acos(std::clamp(v.normal.y, -1.0f, 1.0f)) / kPi, 1e-5f);
    }
  }
}

TEST(Primitives, IcosphereBuildsLevelEightAndClampsAbove) {
  const Mesh mesh = makeIcosphere(1.0f, 99); // the loader allows 0..8
  EXPECT_EQ(mesh.triangleCount(), 20u << 16);
  for (std::uint32_t index : mesh.indices) ASSERT_LT(index, mesh.vertices.size());
}

TEST(Primitives, PlaneTopologyWindingAndNormals) {
  for (glm::uvec2 n : {glm::uvec2(1, 1), glm::uvec2(3, 5)}) {
    SCOPED_TRACE(std::to_string(n.x) + "x" + std::to_string(n.y));
    const glm::vec2 size(4.0f, 2.0f);
    const Mesh mesh = makePlane(size, n);
    checkMesh(mesh, up);
    EXPECT_EQ(mesh.triangleCount(), 2 * n.x * n.y);
    EXPECT_EQ(mesh.vertices.size(), (n.x + 1) * (n.y + 1));
    for (const Vertex &v : mesh.vertices) {
      EXPECT_EQ(v.normal, glm::vec3(0, 1, 0));
      EXPECT_EQ(v.position.y, 0.0f);
      EXPECT_NEAR(v.position.x, (v.uv.x - 0.5f) * size.x, 1e-6f);
      EXPECT_NEAR(v.position.z, (v.uv.y - 0.5f) * size.y, 1e-6f);
    }
  }
}

TEST(Primitives, CubeTopologyWindingAndNormals) {
  const float size = 3.0f, h = 1.5f;
  const Mesh mesh = makeCube(size);
  checkMesh(mesh, awayFromOrigin);
  EXPECT_EQ(mesh.triangleCount(), 12u);
  EXPECT_EQ(mesh.vertices.size(), 24u);
  for (const Vertex &v : mesh.vertices) {
    // A face normal is an axis, and the vertex lies on that face.
    EXPECT_FLOAT_EQ(std::abs(v.normal.x) + std::abs(v.normal.y) + std::abs(v.normal.z), 1.0f);
    EXPECT_FLOAT_EQ(glm::dot(v.position, v.normal), h);
    for (int i = 0; i < 3; ++i) EXPECT_FLOAT_EQ(std::abs(v.position[i]), h);
  }
  // Each triangle's winding agrees with its vertices' face normal.
  for (std::uint32_t t = 0; t < mesh.triangleCount(); ++t) {
    const Vertex &a = mesh.vertices[mesh.indices[3 * t]];
    const Vertex &b = mesh.vertices[mesh.indices[3 * t + 1]];
    const Vertex &c = mesh.vertices[mesh.indices[3 * t + 2]];
    EXPECT_EQ(a.normal, b.normal);
    EXPECT_EQ(a.normal, c.normal);
    EXPECT_GT(glm::dot(glm::cross(b.position - a.position, c.position - a.position), a.normal),
              0.0f);
  }
}

TEST(Primitives, CylinderTopologyWindingAndNormals) {
  for (std::uint32_t segments : {3u, 24u}) {
    SCOPED_TRACE(std::to_string(segments) + " segments");
    const float r = 0.75f, height = 2.5f;
    const Mesh mesh = makeCylinder(r, height, segments);
    checkMesh(mesh, awayFromOrigin);
    expectSideSeamClosed(mesh, segments, [](const Vertex &v) { return v.normal.y == 0.0f; });
    EXPECT_EQ(mesh.triangleCount(), 4 * segments);
    for (const Vertex &v : mesh.vertices) {
      if (std::abs(v.normal.y) == 1.0f) { // cap
        EXPECT_EQ(v.position.y, 0.5f * height * v.normal.y);
        EXPECT_LE(glm::length(glm::vec2(v.position.x, v.position.z)), r * (1 + 1e-6f));
        continue;
      }
      EXPECT_NEAR(std::abs(v.position.y), 0.5f * height, 1e-6f);
      expectNear(v.normal, glm::vec3(v.position.x, 0.0f, v.position.z) / r, kUnitTolerance,
                 "side normal vs position");
    }
  }
}

TEST(Primitives, ConeTopologyWindingAndNormals) {
  for (std::uint32_t segments : {3u, 20u}) {
    SCOPED_TRACE(std::to_string(segments) + " segments");
    const float r = 1.0f, h = 2.0f;
    const Mesh mesh = makeCone(r, h, segments);
    checkMesh(mesh, awayFromOrigin);
    expectSideSeamClosed(mesh, segments, [](const Vertex &v) { return v.normal.y > 0.0f; });
    EXPECT_EQ(mesh.triangleCount(), 2 * segments);
    for (const Vertex &v : mesh.vertices) {
      if (v.normal.y == -1.0f) { // base cap
        EXPECT_EQ(v.position.y, -0.5f * h);
        continue;
      }
      // Side: the analytic normal at φ = 2πu (the apex's u is its segment's middle).
      const float phi = 2.0f * kPi * v.uv.x;
      const glm::vec3 expected =
          glm::normalize(glm::vec3(h * std::cos(phi), r, -h * std::sin(phi)));
      expectNear(v.normal, expected, kUnitTolerance, "side normal");
      const float radiusAtY = r * (0.5f * h - v.position.y) / h;
      expectNear(v.position,
                 glm::vec3(radiusAtY * std::cos(phi), v.position.y, -radiusAtY * std::sin(phi)),
                 1e-5f, "side position vs u");
    }
  }
}

TEST(Primitives, TorusTopologyWindingAndNormals) {
  for (auto [segments, rings] : {std::pair{3u, 3u}, std::pair{24u, 12u}}) {
    SCOPED_TRACE(std::to_string(segments) + "x" + std::to_string(rings));
    const float radius = 1.0f, tube = 0.3f;
    // The closest point of the tube's centre circle to a point on the surface.
    auto tubeCentre = [&](const glm::vec3 &p) {
      return radius * glm::normalize(glm::vec3(p.x, 0.0f, p.z));
    };
    // Each corner's own tube centre: a coarse triangle's centroid can lie far from the surface.
    auto outward = [&](const glm::vec3 &a, const glm::vec3 &b, const glm::vec3 &c) {
      return (a - tubeCentre(a)) + (b - tubeCentre(b)) + (c - tubeCentre(c));
    };
    const Mesh mesh = makeTorus(radius, tube, segments, rings);
    checkMesh(mesh, outward, {.maxUSpan = 1.0f / segments + 1e-6f});
    EXPECT_EQ(mesh.triangleCount(), 2 * segments * rings);
    EXPECT_EQ(mesh.vertices.size(), (segments + 1) * (rings + 1));
    for (const Vertex &v : mesh.vertices) {
      expectNear(v.normal, (v.position - tubeCentre(v.position)) / tube, kUnitTolerance,
                 "normal vs position");
    }
  }
}

TEST(Primitives, BelowMinimumParametersStayValid) {
  // The loader rejects these; the generators clamp instead of dividing by zero.
  checkMesh(makeSphere(1.0f, 0, 0), awayFromOrigin);
  checkMesh(makeCylinder(1.0f, 1.0f, 1), awayFromOrigin);
  checkMesh(makeCone(1.0f, 1.0f, 2), awayFromOrigin);
  checkMesh(makePlane({1.0f, 1.0f}, {0, 0}), up);
  EXPECT_EQ(makeTorus(1.0f, 0.25f, 0, 1).triangleCount(), 2u * 3u * 3u);
}

TEST(Primitives, BuildMeshDispatchesOnType) {
  MeshDesc desc;
  desc.radius = 1.25f, desc.tube = 0.2f, desc.height = 3.0f, desc.size = 0.5f;
  desc.planeSize = {3.0f, 1.0f}, desc.planeSubdivisions = {2, 4};
  desc.segments = 9, desc.rings = 5, desc.subdivisions = 2;
  auto same = [](const Mesh &a, const Mesh &b) {
    return a.indices == b.indices && a.vertices.size() == b.vertices.size() &&
           std::memcmp(a.vertices.data(), b.vertices.data(), a.vertices.size() * sizeof(Vertex)) ==
               0;
  };
  const std::pair<MeshType, Mesh> cases[] = {
      {MeshType::Sphere, makeSphere(1.25f, 9, 5)},
      {MeshType::Icosphere, makeIcosphere(1.25f, 2)},
      {MeshType::Plane, makePlane({3.0f, 1.0f}, {2, 4})},
      {MeshType::Cube, makeCube(0.5f)},
      {MeshType::Cylinder, makeCylinder(1.25f, 3.0f, 9)},
      {MeshType::Cone, makeCone(1.25f, 3.0f, 9)},
      {MeshType::Torus, makeTorus(1.25f, 0.2f, 9, 5)},
  };
  for (const auto &[type, expected] : cases) {
    desc.type = type;
    EXPECT_TRUE(same(buildMesh(desc), expected)) << "mesh type " << int(type);
  }
}

// --- computeSmoothNormals --------------------------------------------------------------------

TEST(SmoothNormals, ReproduceSphereNormalsAcrossTheSeam) {
  for (auto [segments, rings, tolerance] :
       {std::tuple{32u, 16u, 1e-2f}, std::tuple{128u, 64u, 1e-3f}}) {
    SCOPED_TRACE(std::to_string(segments) + "x" + std::to_string(rings));
    const Mesh analytic = makeSphere(1.0f, segments, rings);
    Mesh smooth = analytic;
    computeSmoothNormals(smooth);
    EXPECT_LT(maxNormalError(smooth, analytic), tolerance);
    // Seam duplicates (u = 0 and u = 1) end up with the very same normal.
    for (std::size_t i = 0; i < smooth.vertices.size(); ++i) {
      if (smooth.vertices[i].uv.x != 1.0f) continue;
      const Vertex &seam = smooth.vertices[i];
      const Vertex &start = smooth.vertices[i - segments];
      ASSERT_EQ(start.position, seam.position);
      EXPECT_EQ(start.normal, seam.normal);
    }
  }
}

TEST(SmoothNormals, ReproduceIcosphereNormals) {
  const Mesh analytic = makeIcosphere(1.0f, 3);
  Mesh smooth = analytic;
  computeSmoothNormals(smooth);
  EXPECT_LT(maxNormalError(smooth, analytic), 1e-2f);
}

TEST(SmoothNormals, WithoutWeldingTheSeamStaysOpen) {
  // Unwelded, a seam vertex sees only the triangles on its own side, so the two copies lean apart.
  const std::uint32_t segments = 8;
  Mesh open = makeSphere(1.0f, segments, 4);
  computeSmoothNormals(open, false);
  for (std::size_t i = 0; i < open.vertices.size(); ++i) {
    if (open.vertices[i].uv.x != 1.0f) continue;
    EXPECT_GT(glm::length(open.vertices[i].normal - open.vertices[i - segments].normal), 0.1f);
  }
}

TEST(SmoothNormals, CubeCornersWeldToDiagonals) {
  Mesh welded = makeCube(2.0f);
  computeSmoothNormals(welded, true);
  for (const Vertex &v : welded.vertices) {
    expectNear(v.normal, glm::normalize(v.position), 1e-6f, "corner normal");
  }
  const Mesh analytic = makeCube(2.0f);
  Mesh open = analytic;
  computeSmoothNormals(open, false);
  EXPECT_LT(maxNormalError(open, analytic), 1e-6f);
}

TEST(SmoothNormals, ZeroAreaTrianglesContributeNothing) {
  const glm::vec3 fallback(1.0f, 0.0f, 0.0f);
  Mesh line;
  line.vertices = {{{0, 0, 0}, {0, 1, 0}, {0, 0}},
                   {{1, 1, 1}, {0, 1, 0}, {0, 0}},
                   {{2, 2, 2}, {0, 1, 0}, {0, 0}}};
  line.indices = {0, 1, 2, 0, 0, 1};
  computeSmoothNormals(line, true, fallback);
  for (const Vertex &v : line.vertices) EXPECT_EQ(v.normal, fallback);

  // A collinear triangle hanging off a quad's edge leaves the quad's normals alone.
  Mesh sheet = quad(false);
  sheet.vertices.push_back({{0.5f, 0, 0}, {0, 0, 1}, {0.5f, 0}});
  sheet.indices.insert(sheet.indices.end(), {0, 4, 3});
  computeSmoothNormals(sheet, false, fallback);
  for (std::size_t i = 0; i < 4; ++i) {
    expectNear(sheet.vertices[i].normal, glm::vec3(0, 1, 0), 1e-7f, "quad normal");
  }
  EXPECT_EQ(sheet.vertices[4].normal, fallback);
}

TEST(SmoothNormals, WeldedDoubleSidedSheetGetsTheFallback) {
  const glm::vec3 fallback(0.0f, 0.0f, 1.0f);
  Mesh sheet = quad(false);
  append(sheet, quad(true));
  Mesh welded = sheet;
  computeSmoothNormals(welded, true, fallback);
  for (const Vertex &v : welded.vertices) EXPECT_EQ(v.normal, fallback);

  // Unwelded, each side keeps its own normal.
  computeSmoothNormals(sheet, false, fallback);
  for (std::size_t i = 0; i < sheet.vertices.size(); ++i) {
    expectNear(sheet.vertices[i].normal, glm::vec3(0, i < 4 ? 1 : -1, 0), 1e-7f, "side normal");
  }
}

// --- computeFaces ----------------------------------------------------------------------------

TEST(Faces, CentroidAndWindingOrientedUnitNormal) {
  for (const Mesh &mesh : {makeSphere(1.0f, 12, 6), makeCube(1.0f), makeTorus(1.0f, 0.4f, 8, 6),
                           makeCone(1.0f, 2.0f, 5)}) {
    const std::vector<gpu::GpuFace> faces = computeFaces(mesh);
    ASSERT_EQ(faces.size(), mesh.triangleCount());
    for (std::uint32_t t = 0; t < mesh.triangleCount(); ++t) {
      const glm::vec3 a = mesh.vertices[mesh.indices[3 * t]].position;
      const glm::vec3 b = mesh.vertices[mesh.indices[3 * t + 1]].position;
      const glm::vec3 c = mesh.vertices[mesh.indices[3 * t + 2]].position;
      const glm::vec3 n(faces[t].normal);
      expectNear(glm::vec3(faces[t].center), (a + b + c) / 3.0f, 1e-6f, "centroid");
      expectNear(n, glm::normalize(glm::cross(b - a, c - a)), 1e-5f, "normal");
      expectUnit(n, "face " + std::to_string(t));
      // The mean UV (flat shading samples the texture there).
      const glm::vec2 uv =
          (mesh.vertices[mesh.indices[3 * t]].uv + mesh.vertices[mesh.indices[3 * t + 1]].uv +
           mesh.vertices[mesh.indices[3 * t + 2]].uv) /
          3.0f;
      EXPECT_NEAR(gpu::faceCentroidUv(faces[t]).x, uv.x, 1e-6f);
      EXPECT_NEAR(gpu::faceCentroidUv(faces[t]).y, uv.y, 1e-6f);
    }
  }
}

TEST(Faces, BitIdenticalUnderIndexRotation) {
  for (const Mesh &mesh :
       {makeSphere(1.3f, 17, 9), makeIcosphere(0.7f, 2), makeTorus(1.1f, 0.35f, 13, 7),
        makeCylinder(0.9f, 1.7f, 11), makePlane({2.3f, 1.1f}, {3, 3})}) {
    const std::vector<gpu::GpuFace> faces = computeFaces(mesh);
    const Mesh once = rotateIndices(mesh);
    for (const Mesh &rotated : {once, rotateIndices(once)}) {
      const std::vector<gpu::GpuFace> other = computeFaces(rotated);
      ASSERT_EQ(other.size(), faces.size());
      EXPECT_EQ(std::memcmp(other.data(), faces.data(), faces.size() * sizeof(gpu::GpuFace)), 0);
    }
  }
}

TEST(Faces, DegenerateTriangleUsesVertexNormals) {
  Mesh mesh;
  const glm::vec3 n0 = glm::normalize(glm::vec3(1, 1, 0)), n1(0, 1, 0);
  // Three normals 120° apart in the XY plane sum to (almost) nothing.
  const float s = std::sqrt(3.0f) / 2.0f;
  mesh.vertices = {{{0, 0, 0}, n0, {0, 0}},
                   {{1, 0, 0}, n1, {0, 0}},
                   {{2, 0, 0}, n1, {0, 0}},
                   {{5, 5, 5}, {1, 0, 0}, {0, 0}},
                   {{5, 5, 5}, {-0.5f, s, 0}, {0, 0}},
                   {{5, 5, 5}, {-0.5f, -s, 0}, {0, 0}}};
  mesh.indices = {0, 1, 2, 1, 2, 0, 3, 4, 5, 5, 3, 4};
  const std::vector<gpu::GpuFace> faces = computeFaces(mesh);
  ASSERT_EQ(faces.size(), 4u);
  expectNear(glm::vec3(faces[0].normal), glm::normalize(n0 + n1 + n1), 1e-6f, "collinear");
  EXPECT_EQ(std::memcmp(&faces[0], &faces[1], sizeof(gpu::GpuFace)), 0);
  // Vertex normals that cancel leave +z.
  EXPECT_EQ(glm::vec3(faces[2].normal), glm::vec3(0, 0, 1));
  EXPECT_EQ(std::memcmp(&faces[2], &faces[3], sizeof(gpu::GpuFace)), 0);
  for (const gpu::GpuFace &f : faces) EXPECT_FALSE(glm::any(glm::isnan(f.normal)));
}

} // namespace
} // namespace sl
