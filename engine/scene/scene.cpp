#include "scene/scene.h"

namespace sl {

// The names here are the ones scene files use (docs/scene-format.md); the loader parses with them.

std::optional<ShadingMethod> parseShadingMethod(std::string_view name) {
  for (ShadingMethod method : kAllShadingMethods)
    if (name == toString(method)) return method;
  return std::nullopt;
}

const char *toString(ShadingMethod method) {
  switch (method) {
  case ShadingMethod::Flat:
    return "flat";
  case ShadingMethod::Gouraud:
    return "gouraud";
  case ShadingMethod::Phong:
    return "phong";
  }
  return "unknown";
}

const char *toString(LightType type) {
  switch (type) {
  case LightType::Ambient:
    return "ambient";
  case LightType::Directional:
    return "directional";
  case LightType::Point:
    return "point";
  case LightType::Spot:
    return "spot";
  }
  return "unknown";
}

const char *toString(MeshType type) {
  switch (type) {
  case MeshType::Sphere:
    return "sphere";
  case MeshType::Icosphere:
    return "icosphere";
  case MeshType::Plane:
    return "plane";
  case MeshType::Cube:
    return "cube";
  case MeshType::Cylinder:
    return "cylinder";
  case MeshType::Cone:
    return "cone";
  case MeshType::Torus:
    return "torus";
  }
  return "unknown";
}

ShadingMethod effectiveShading(const Scene &scene, const Object &object,
                               std::optional<ShadingMethod> override) {
  if (override) return *override;
  if (object.shading) return *object.shading;
  return scene.output.shading;
}

} // namespace sl
