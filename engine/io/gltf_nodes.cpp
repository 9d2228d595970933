#include "io/gltf_nodes.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include <fmt/format.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "io/gltf_materials.h"
#include "io/gltf_meshes.h"
#include "io/gltf_messages.h"

namespace sl::gltf {

namespace {

glm::dmat4 localMatrix(const tinygltf::Node &n, int index) {
  if (n.matrix.size() == 16) {
    glm::dmat4 m = glm::make_mat4(n.matrix.data());   // column-major, as glTF
    m[0][3] = m[1][3] = m[2][3] = 0.0, m[3][3] = 1.0; // affine within 1e-6: made exact
    return m;
  }
  glm::dmat4 m(1.0);
  if (n.translation.size() == 3) m = glm::translate(m, glm::make_vec3(n.translation.data()));
  if (n.rotation.size() == 4) {
    glm::dquat q;
    q.x = n.rotation[0], q.y = n.rotation[1], q.z = n.rotation[2], q.w = n.rotation[3];
    const double length = glm::length(q);
    if (!(length > 1e-12)) fail(fmt::format("nodes[{}].rotation: the quaternion is zero", index));
    m *= glm::mat4_cast(q / length);
  }
  if (n.scale.size() == 3) m = glm::scale(m, glm::make_vec3(n.scale.data()));
  return m;
}

// Every node's parent (−1 for none), after checking that the nodes form disjoint trees: no node
// with two parents, no cycle.
std::vector<int> parents(const tinygltf::Model &model) {
  std::vector<int> parent(model.nodes.size(), -1);
  for (std::size_t n = 0; n < model.nodes.size(); ++n)
    for (int child : model.nodes[n].children) {
      if (std::size_t(child) == n)
        fail(fmt::format("nodes[{}]: the node is its own child (a cycle)", n));
      if (parent[std::size_t(child)] >= 0)
        fail(fmt::format("nodes[{}]: the node has two parents (nodes {} and {})", child,
                         parent[std::size_t(child)], n));
      parent[std::size_t(child)] = int(n);
    }
  // Each node has at most one parent, so a cycle shows as a walk up that meets itself.
  std::vector<std::uint8_t> state(model.nodes.size(), 0); // 0 unseen, 1 on this walk, 2 done
  for (std::size_t start = 0; start < model.nodes.size(); ++start) {
    int n = int(start);
    while (n >= 0 && state[std::size_t(n)] == 0)
      state[std::size_t(n)] = 1, n = parent[std::size_t(n)];
    if (n >= 0 && state[std::size_t(n)] == 1) {
      std::string cycle = std::to_string(n);
      for (int m = parent[std::size_t(n)]; m != n; m = parent[std::size_t(m)])
        cycle = std::to_string(m) + " → " + cycle;
      fail(fmt::format("nodes: the hierarchy has a cycle ({} → {})", n, cycle));
    }
    for (n = int(start); n >= 0 && state[std::size_t(n)] == 1; n = parent[std::size_t(n)])
      state[std::size_t(n)] = 2;
  }
  return parent;
}

// The matrix as the renderer will use it (float), with an invertible upper 3×3 (the normal
// matrix is its inverse-transpose); nullopt otherwise.
std::optional<glm::mat4> usableMatrix(const glm::dmat4 &m) {
  const glm::mat4 f(m);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(f[c][r])) return std::nullopt;
  const glm::mat3 upper(f);
  if (!std::isnormal(glm::determinant(upper))) return std::nullopt;
  const glm::mat3 inverse = glm::inverse(upper);
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r)
      if (!std::isfinite(inverse[c][r])) return std::nullopt;
  return f;
}

std::string nodeLabel(const tinygltf::Model &model, int index) {
  const tinygltf::Node &n = model.nodes[std::size_t(index)];
  if (!n.name.empty()) return n.name;
  if (n.mesh >= 0 && !model.meshes[std::size_t(n.mesh)].name.empty())
    return model.meshes[std::size_t(n.mesh)].name;
  return fmt::format("node {}", index);
}

// A node's frame for cameras and lights: position, and its −Z (forward) and +Y (up) axes,
// normalised; nullopt when the matrix collapses them.
struct Frame {
  glm::vec3 position, forward, up;
};

std::optional<Frame> nodeFrame(const glm::dmat4 &world) {
  const std::optional<glm::vec3> forward = unit(-glm::dvec3(world[2]));
  const std::optional<glm::vec3> up = unit(glm::dvec3(world[1]));
  const glm::vec3 position(world[3]);
  if (!forward || !up || !std::isfinite(position.x + position.y + position.z)) return std::nullopt;
  if (glm::length(glm::cross(*forward, *up)) < 1e-6f) return std::nullopt;
  return Frame{position, *forward, *up};
}

// The frame of the node that places a camera or light (`what` `index`); nullopt, with a warning,
// when its matrix is degenerate.
std::optional<Frame> placingFrame(Converter &cv, const glm::dmat4 &world, int nodeIndex,
                                  std::string_view what, int index) {
  std::optional<Frame> frame = nodeFrame(world);
  if (!frame)
    cv.warn(fmt::format("nodes[{}]: {} {} skipped: the node's matrix is degenerate", nodeIndex,
                        what, index));
  return frame;
}

// glTF gives a spot light's falloff from the inner to the outer cone (KHR_lights_punctual:
// (cos θ − cos outer)/(cos inner − cos outer), clamped, squared); shadelab has cos^e. e is chosen
// so the two agree halfway between the cones; 0 (a hard edge) when they coincide.
float spotExponent(double inner, double outer) {
  const double mid = 0.5 * (inner + outer);
  const double cosMid = std::cos(mid);
  if (outer - inner < 1e-6 || !(cosMid > 0.0) || !(cosMid < 1.0)) return 0.0f;
  const double t = (cosMid - std::cos(outer)) / (std::cos(inner) - std::cos(outer));
  return float(std::clamp(std::log(t * t) / std::log(cosMid), 0.0, 1000.0));
}

} // namespace

std::vector<std::optional<glm::dmat4>> worldMatrices(const tinygltf::Model &model, int scene) {
  const std::vector<int> parent = parents(model);
  std::vector<std::optional<glm::dmat4>> world(model.nodes.size());
  std::vector<int> stack;
  for (int root : model.scenes[std::size_t(scene)].nodes) {
    if (parent[std::size_t(root)] >= 0)
      fail(fmt::format("scenes[{}].nodes: node {} is a child of node {}; a scene lists root nodes",
                       scene, root, parent[std::size_t(root)]));
    stack.push_back(root);
  }
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    const int p = parent[std::size_t(n)];
    const glm::dmat4 local = localMatrix(model.nodes[std::size_t(n)], n);
    world[std::size_t(n)] = p >= 0 ? *world[std::size_t(p)] * local : local;
    for (int child : model.nodes[std::size_t(n)].children) stack.push_back(child);
  }
  return world;
}

void importMeshNode(Converter &cv, int index, const glm::dmat4 &world) {
  const tinygltf::Node &node = cv.model.nodes[std::size_t(index)];
  const std::optional<glm::mat4> matrix = usableMatrix(world);
  if (!matrix) {
    cv.warn(fmt::format("nodes[{}]: its world matrix is singular or overflows (a zero scale?); "
                        "its mesh is skipped",
                        index));
    return;
  }
  const tinygltf::Mesh &mesh = cv.model.meshes[std::size_t(node.mesh)];
  const bool morphs = std::any_of(mesh.primitives.begin(), mesh.primitives.end(),
                                  [](const tinygltf::Primitive &p) { return !p.targets.empty(); });
  if (morphs && cv.warnedPrimitives.insert({node.mesh, -1}).second)
    cv.warn(fmt::format("{}: morph targets are ignored (the base shape is imported)",
                        meshLabel(cv.model, node.mesh)));
  for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
    const tinygltf::Primitive &primitive = mesh.primitives[p];
    const int mode = primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;
    const bool hasPosition = primitive.attributes.count("POSITION") > 0;
    if (!isTriangleMode(mode) || !hasPosition) {
      if (cv.warnedPrimitives.insert({node.mesh, int(p)}).second)
        cv.warn(fmt::format("{} primitive {}: {} skipped", meshLabel(cv.model, node.mesh), p,
                            hasPosition ? std::string(modeName(mode)) + " are"
                                        : std::string("no POSITION; the primitive is")));
      continue;
    }
    Object object;
    object.name = fmt::format("{}/primitive {}", nodeLabel(cv.model, index), p);
    object.material =
        primitive.material >= 0 ? std::uint32_t(primitive.material) : defaultMaterial(cv);
    const int uvSet = primitive.material >= 0 ? cv.uvSets[std::size_t(primitive.material)] : 0;
    object.mesh.type = MeshType::Triangles;
    object.mesh.meshIndex = primitiveMesh(cv, node.mesh, int(p), uvSet);
    object.parent = *matrix;
    const Mesh &built = cv.out.scene.meshes[object.mesh.meshIndex];
    if (built.indices.empty()) {
      if (cv.warnedPrimitives.insert({node.mesh, int(p)}).second)
        cv.warn(fmt::format("{} primitive {}: no triangles; skipped",
                            meshLabel(cv.model, node.mesh), p));
      continue;
    }
    cv.cost.chargeInstance(built.triangleCount(), fmt::format("nodes[{}]", index));
    cv.out.scene.objects.push_back(std::move(object));
  }
}

void importLight(Converter &cv, int nodeIndex, const glm::dmat4 &world) {
  const tinygltf::Value *ext =
      extension(cv.model.nodes[std::size_t(nodeIndex)].extensions, "KHR_lights_punctual");
  if (!ext || !ext->IsObject() || !ext->Has("light")) return;
  const int index = ext->Get("light").GetNumberAsInt();
  const tinygltf::Light &l = cv.model.lights.at(std::size_t(index));
  const std::optional<Frame> frame = placingFrame(cv, world, nodeIndex, "light", index);
  if (!frame) return;
  Light light;
  light.name = l.name.empty() ? fmt::format("light {}", index) : l.name;
  glm::dvec3 colour(1.0);
  if (l.color.size() == 3) colour = {l.color[0], l.color[1], l.color[2]};
  light.diffuse = light.specular = glm::vec3(colour * l.intensity);
  if (!std::isfinite(light.diffuse.x + light.diffuse.y + light.diffuse.z))
    fail(fmt::format("KHR_lights_punctual lights[{}]: colour × intensity overflows a 32-bit float",
                     index));
  light.position = frame->position;
  light.direction = frame->forward;
  light.attenuation = {0.0f, 0.0f, 1.0f}; // inverse square, as glTF
  if (l.type == "directional") {
    light.type = LightType::Directional;
    light.attenuation = {1.0f, 0.0f, 0.0f};
  } else if (l.type == "spot") {
    light.type = LightType::Spot;
    light.cutoffDegrees = float(glm::degrees(l.spot.outerConeAngle));
    light.exponent = spotExponent(l.spot.innerConeAngle, l.spot.outerConeAngle);
  } else {
    light.type = LightType::Point;
  }
  // glTF's range (point and spot; 0: none), unscaled by the node as the extension says of every
  // light property but the placement, and its window is the one lighting.h applies.
  if (light.type != LightType::Directional) light.range = float(l.range);
  cv.out.scene.lights.push_back(std::move(light));
}

// glTF cameras look down their node's −Z with +Y up. An infinite perspective (no zfar) gets a far
// plane beyond the model: 1.1 × the distance to the farthest corner of the world bounds, at
// least 2 × znear.
void importCamera(Converter &cv, int nodeIndex, const glm::dmat4 &world) {
  const int index = cv.model.nodes[std::size_t(nodeIndex)].camera;
  const tinygltf::Camera &c = cv.model.cameras.at(std::size_t(index));
  const std::optional<Frame> frame = placingFrame(cv, world, nodeIndex, "camera", index);
  if (!frame) return;
  Camera camera;
  camera.position = frame->position;
  camera.target = frame->position + frame->forward;
  camera.up = frame->up;
  if (c.type == "orthographic") {
    camera.orthographic = true;
    camera.orthoHeight = float(2.0 * std::fabs(c.orthographic.ymag));
    camera.farPlane = float(c.orthographic.zfar);
    // glTF allows znear = 0 for orthographic cameras; shadelab needs near > 0.
    camera.nearPlane = std::max(float(c.orthographic.znear), camera.farPlane * 1e-6f);
  } else {
    camera.fovYDegrees = float(glm::degrees(c.perspective.yfov));
    camera.nearPlane = float(c.perspective.znear);
    if (c.perspective.zfar > 0.0) {
      camera.farPlane = float(c.perspective.zfar);
    } else {
      float farthest = 0.0f;
      for (int corner = 0; corner < 8; ++corner) {
        const glm::vec3 p((corner & 1) ? cv.out.boundsMax.x : cv.out.boundsMin.x,
                          (corner & 2) ? cv.out.boundsMax.y : cv.out.boundsMin.y,
                          (corner & 4) ? cv.out.boundsMax.z : cv.out.boundsMin.z);
        farthest = std::max(farthest, glm::length(p - camera.position));
      }
      camera.farPlane = std::max(1.1f * farthest, 2.0f * camera.nearPlane);
    }
  }
  if (!(camera.orthoHeight > 0.0f) || !(camera.farPlane > camera.nearPlane) ||
      !std::isfinite(camera.farPlane)) {
    cv.warn(
        fmt::format("cameras[{}]: skipped: its planes or size do not fit a 32-bit float", index));
    return;
  }
  cv.out.cameras.push_back(camera);
}

void computeBounds(Converter &cv) {
  glm::vec3 lo(FLT_MAX), hi(-FLT_MAX);
  for (const Object &o : cv.out.scene.objects)
    for (const Vertex &v : cv.out.scene.meshes[o.mesh.meshIndex].vertices) {
      const glm::vec3 p(o.parent * glm::vec4(v.position, 1.0f));
      lo = glm::min(lo, p), hi = glm::max(hi, p);
    }
  if (cv.out.scene.objects.empty()) return;
  if (!std::isfinite(lo.x + lo.y + lo.z + hi.x + hi.y + hi.z))
    fail("vertex positions overflow a 32-bit float in world space");
  cv.out.boundsMin = lo, cv.out.boundsMax = hi;
}

} // namespace sl::gltf
