#include "shading/pack.h"

#include "shading/shadow_views.h"

#include <algorithm>
#include <cmath>

namespace sl {

LightCounts countLights(const Scene &scene) {
  LightCounts c;
  for (const Light &l : scene.lights) {
    switch (l.type) {
    case LightType::Ambient:
      ++c.ambient;
      break;
    case LightType::Directional:
      ++c.directional;
      break;
    case LightType::Point:
      ++c.point;
      break;
    case LightType::Spot:
      ++c.spot;
      break;
    }
  }
  return c;
}

gpu::GpuLight packLight(const Light &light) {
  gpu::GpuLight g{};
  g.position = glm::vec4(light.position, light.attenuation.x);
  // cos(cutoff) in .w. A cutoff of 180° must admit every direction, including spotDot = −1 − ε
  // from rounding, so it is stored below −1.
  const float cosCutoff = light.cutoffDegrees >= 180.0f
                              ? -2.0f
                              : float(std::cos(double(light.cutoffDegrees) * M_PI / 180.0));
  g.direction = glm::vec4(light.direction, cosCutoff);
  g.ambient = glm::vec4(light.ambient, light.exponent);
  g.diffuse = glm::vec4(light.diffuse, light.attenuation.y);
  g.specular = glm::vec4(light.specular, light.attenuation.z);
  return g;
}

gpu::GpuMaterial packMaterial(const Material &material) {
  gpu::GpuMaterial g{};
  g.ambient = glm::vec4(material.ambient, material.shininess);
  g.diffuse = glm::vec4(material.diffuse, float(std::uint32_t(material.specularModel)));
  g.specular = glm::vec4(material.specular, 0.0f);
  g.effects = glm::vec4(material.reflect, material.refractAmount, material.ior,
                        material.fresnel ? 1.0f : 0.0f);
  g.emissive = glm::vec4(material.emissive, 0.0f);
  return g;
}

std::array<glm::vec4, 2> packUvTransform(const TextureRef &t) {
  const float c = std::cos(t.rotation), s = std::sin(t.rotation);
  return {glm::vec4(c * t.scale.x, s * t.scale.y, t.offset.x, 0.0f),
          glm::vec4(-s * t.scale.x, c * t.scale.y, t.offset.y, 0.0f)};
}

gpu::GpuFrame packFrame(const Scene &scene, const glm::mat4 &viewProj) {
  gpu::GpuFrame f{};
  f.viewProj = viewProj;
  f.eye = glm::vec4(scene.camera.position, 1.0f);
  const LightCounts c = countLights(scene);
  f.lightCounts = glm::uvec4(c.ambient, c.directional, c.point, c.spot);
  glm::vec3 ambient(0.0f);
  for (const Light &l : scene.lights) ambient += l.ambient;
  f.ambientSum = glm::vec4(ambient, 0.0f);
  const Environment &env = scene.environment;
  const bool image = env.type == EnvironmentType::Image;
  f.environment.zenith = glm::vec4(env.zenith, image ? 1.0f : 0.0f);
  f.environment.horizon = glm::vec4(env.horizon, env.enabled ? 1.0f : 0.0f);
  f.environment.ground = glm::vec4(env.ground, image ? env.intensity : 0.0f);
  f.invViewProj = glm::inverse(viewProj);
  const ShadowLayout shadows = shadowLayout(scene);
  std::uint32_t next = 0;
  for (std::uint32_t index : packedLightOrder(scene)) {
    if (next >= gpu::kMaxLights) break;
    f.lights[next] = packLight(scene.lights[index]);
    f.lights[next].shadow.x = float(shadows.firstView[next] + 1);
    ++next;
  }
  return f;
}

std::vector<std::uint32_t> packedLightOrder(const Scene &scene) {
  std::vector<std::uint32_t> order;
  order.reserve(scene.lights.size());
  for (LightType type :
       {LightType::Ambient, LightType::Directional, LightType::Point, LightType::Spot})
    for (std::uint32_t i = 0; i < scene.lights.size(); ++i)
      if (scene.lights[i].type == type) order.push_back(i);
  return order;
}

namespace {
glm::dvec4 d(glm::vec4 v) { return glm::dvec4(v); }
gpud::GpuLight toDouble(const gpu::GpuLight &l) {
  return {d(l.position), d(l.direction), d(l.ambient), d(l.diffuse), d(l.specular), d(l.shadow)};
}
} // namespace

gpud::GpuMaterial toDouble(const gpu::GpuMaterial &m) {
  return {d(m.ambient), d(m.diffuse), d(m.specular), d(m.effects), d(m.emissive)};
}

gpud::GpuFrame toDouble(const gpu::GpuFrame &f) {
  gpud::GpuFrame g{};
  g.viewProj = glm::dmat4(f.viewProj);
  g.eye = d(f.eye);
  g.ambientSum = d(f.ambientSum);
  g.environment = {d(f.environment.zenith), d(f.environment.horizon), d(f.environment.ground)};
  g.invViewProj = glm::dmat4(f.invViewProj);
  g.lightCounts = f.lightCounts;
  for (std::uint32_t i = 0; i < gpu::kMaxLights; ++i) g.lights[i] = toDouble(f.lights[i]);
  return g;
}

} // namespace sl
