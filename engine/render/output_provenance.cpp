#include "render/output_provenance.h"

#include <algorithm>

#include <fmt/format.h>

namespace sl {

namespace {

std::string methodsDrawn(const Scene &scene, std::optional<ShadingMethod> shading) {
  if (shading) return toString(*shading);
  std::string names;
  for (ShadingMethod m : kAllShadingMethods) {
    const bool drawn =
        std::any_of(scene.objects.begin(), scene.objects.end(),
                    [&](const Object &o) { return o.shading.value_or(scene.output.shading) == m; });
    if (drawn) names += (names.empty() ? "" : ", ") + std::string(toString(m));
  }
  return names.empty() ? toString(scene.output.shading) : names; // no objects: the default
}

std::string vectorText(const glm::vec3 &v) { return fmt::format("({}, {}, {})", v.x, v.y, v.z); }

} // namespace

std::string cameraPose(const Camera &c) {
  return fmt::format("position {}, target {}, up {}, {}", vectorText(c.position),
                     vectorText(c.target), vectorText(c.up),
                     c.orthographic ? fmt::format("ortho_height {}", c.orthoHeight)
                                    : fmt::format("fov_y {}", c.fovYDegrees));
}

Provenance sceneProvenance(const Scene &scene, std::optional<ShadingMethod> shading) {
  const Output &o = scene.output;
  return Provenance{.shading = methodsDrawn(scene, shading),
                    .cameraPose = cameraPose(scene.camera),
                    .width = o.width,
                    .height = o.height,
                    .samples = o.samples,
                    .exposure = fmt::format("{}", o.exposure),
                    .tonemap = toString(o.tonemap),
                    .version = SHADELAB_VERSION}; // CMakeLists.txt project(), as --version
}

void setDevice(Provenance &provenance, const GpuContext &context) {
  provenance.device = context.chosen.name;
  provenance.driver = context.chosen.driver;
}

} // namespace sl
