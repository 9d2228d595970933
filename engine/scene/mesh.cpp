#include "scene/mesh.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <unordered_map>

namespace sl {
namespace {

// A triangle counts as degenerate when twice its area is below this fraction of its longest edge
// squared, i.e. its height over that edge is below this ratio of the edge. Collinear or repeated
// vertices give a zero or rounding-sized cross product in double, whose direction is noise.
constexpr double kDegenerateRatio = 1e-12;

// A weighted normal sum shorter than this fraction of the total weight has cancelled (a vertex on
// a double-sided sheet, say); its direction is rounding noise.
constexpr double kCancelledRatio = 1e-6;

bool isDegenerate(const glm::dvec3 &cross, const glm::dvec3 &e0, const glm::dvec3 &e1,
                  const glm::dvec3 &e2) {
  const double longest = std::max({glm::dot(e0, e0), glm::dot(e1, e1), glm::dot(e2, e2)});
  return !(glm::length(cross) > kDegenerateRatio * longest);
}

// Welding key: the position's bits, with −0 folded onto +0 so that the two zeros weld.
struct PositionKey {
  std::array<std::uint32_t, 3> bits;
  bool operator==(const PositionKey &) const = default;
};

PositionKey positionKey(const glm::vec3 &p) {
  PositionKey key;
  for (int i = 0; i < 3; ++i) key.bits[i] = std::bit_cast<std::uint32_t>(p[i] + 0.0f);
  return key;
}

struct PositionKeyHash {
  std::size_t operator()(const PositionKey &k) const {
    std::uint64_t h = 0xcbf29ce484222325ull; // FNV-1a over the three words
    for (std::uint32_t w : k.bits) h = (h ^ w) * 0x100000001b3ull;
    return std::size_t(h);
  }
};

// Group id per vertex: vertices that share a normal share a group.
std::vector<std::uint32_t> normalGroups(const Mesh &mesh, bool weldByPosition,
                                        std::uint32_t &groupCount) {
  std::vector<std::uint32_t> group(mesh.vertices.size());
  if (!weldByPosition) {
    for (std::uint32_t i = 0; i < group.size(); ++i) group[i] = i;
    groupCount = std::uint32_t(group.size());
    return group;
  }
  std::unordered_map<PositionKey, std::uint32_t, PositionKeyHash> ids;
  ids.reserve(mesh.vertices.size());
  for (std::size_t i = 0; i < group.size(); ++i) {
    auto [it, inserted] =
        ids.try_emplace(positionKey(mesh.vertices[i].position), std::uint32_t(ids.size()));
    group[i] = it->second;
  }
  groupCount = std::uint32_t(ids.size());
  return group;
}

glm::dvec3 toDouble(const glm::vec3 &v) { return glm::dvec3(v); }

// Interior angle at a between the edges towards b and c, robust near 0 and π.
double angleAt(const glm::dvec3 &a, const glm::dvec3 &b, const glm::dvec3 &c) {
  const glm::dvec3 u = b - a, v = c - a;
  return std::atan2(glm::length(glm::cross(u, v)), glm::dot(u, v));
}

// Lexicographic order on position (x, then y, then z); ties broken by the remaining attributes so
// the sorted order never depends on the input order.
bool vertexLess(const Vertex &a, const Vertex &b) {
  const float ka[8] = {a.position.x, a.position.y, a.position.z, a.normal.x,
                       a.normal.y,   a.normal.z,   a.uv.x,       a.uv.y};
  const float kb[8] = {b.position.x, b.position.y, b.position.z, b.normal.x,
                       b.normal.y,   b.normal.z,   b.uv.x,       b.uv.y};
  for (int i = 0; i < 8; ++i) {
    if (ka[i] < kb[i]) return true;
    if (kb[i] < ka[i]) return false;
  }
  return false;
}

gpu::GpuFace computeFace(const Vertex &v0, const Vertex &v1, const Vertex &v2) {
  std::array<Vertex, 3> s = {v0, v1, v2};
  std::sort(s.begin(), s.end(), vertexLess);
  const glm::dvec3 p0 = toDouble(s[0].position), p1 = toDouble(s[1].position),
                   p2 = toDouble(s[2].position);

  gpu::GpuFace face;
  face.center = glm::vec4(glm::vec3((p0 + p1 + p2) / 3.0), 0.0f);
  // The mean UV, where flat shading samples the texture (gpu::faceCentroidUv).
  const glm::dvec2 uv = (glm::dvec2(s[0].uv) + glm::dvec2(s[1].uv) + glm::dvec2(s[2].uv)) / 3.0;
  const auto withUv = [&](gpu::GpuFace f) { return gpu::withFaceCentroidUv(f, glm::vec2(uv)); };

  const glm::dvec3 n = glm::cross(p1 - p0, p2 - p0);
  if (!isDegenerate(n, p1 - p0, p2 - p1, p0 - p2)) {
    // Only the sign comes from the winding order, so a rotated triangle gives the same bits.
    const glm::dvec3 a = toDouble(v0.position);
    const glm::dvec3 winding = glm::cross(toDouble(v1.position) - a, toDouble(v2.position) - a);
    const glm::dvec3 unit = glm::normalize(n);
    face.normal = glm::vec4(glm::vec3(glm::dot(unit, winding) < 0.0 ? -unit : unit), 0.0f);
    return withUv(face);
  }
  const glm::dvec3 sum = toDouble(s[0].normal) + toDouble(s[1].normal) + toDouble(s[2].normal);
  const double length = glm::length(sum);
  face.normal = length > kCancelledRatio ? glm::vec4(glm::vec3(sum / length), 0.0f)
                                         : glm::vec4(0.0f, 0.0f, 1.0f, 0.0f);
  return withUv(face);
}

} // namespace

void computeSmoothNormals(Mesh &mesh, bool weldByPosition, glm::vec3 fallback) {
  std::uint32_t groupCount = 0;
  const std::vector<std::uint32_t> group = normalGroups(mesh, weldByPosition, groupCount);
  std::vector<glm::dvec3> sum(groupCount, glm::dvec3(0.0));
  std::vector<double> weight(groupCount, 0.0);

  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const std::uint32_t idx[3] = {mesh.indices[t], mesh.indices[t + 1], mesh.indices[t + 2]};
    const glm::dvec3 p[3] = {toDouble(mesh.vertices[idx[0]].position),
                             toDouble(mesh.vertices[idx[1]].position),
                             toDouble(mesh.vertices[idx[2]].position)};
    const glm::dvec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
    if (isDegenerate(n, p[1] - p[0], p[2] - p[1], p[0] - p[2])) continue;
    const glm::dvec3 unit = glm::normalize(n);
    for (int k = 0; k < 3; ++k) {
      const double angle = angleAt(p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
      sum[group[idx[k]]] += angle * unit;
      weight[group[idx[k]]] += angle;
    }
  }

  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const std::uint32_t g = group[i];
    const double length = glm::length(sum[g]);
    mesh.vertices[i].normal =
        length > kCancelledRatio * weight[g] ? glm::vec3(sum[g] / length) : fallback;
  }
}

std::vector<gpu::GpuFace> computeFaces(const Mesh &mesh) {
  std::vector<gpu::GpuFace> faces;
  faces.reserve(mesh.triangleCount());
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    faces.push_back(computeFace(mesh.vertices[mesh.indices[t]], mesh.vertices[mesh.indices[t + 1]],
                                mesh.vertices[mesh.indices[t + 2]]));
  }
  return faces;
}

} // namespace sl
