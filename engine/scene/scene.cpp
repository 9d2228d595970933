#include "scene/scene.h"

#include <vector>

#include "core/text.h"

namespace sl {

// The names here are the ones scene files use (docs/scene-format.md); the loader parses with them.

std::optional<ShadingMethod> parseShadingMethod(std::string_view name) {
  for (ShadingMethod method : kAllShadingMethods)
    if (name == toString(method)) return method;
  return std::nullopt;
}

std::optional<Tonemap> parseTonemap(std::string_view name) {
  for (Tonemap tonemap : kAllTonemaps)
    if (name == toString(tonemap)) return tonemap;
  return std::nullopt;
}

std::string tonemapSpellingHint(std::string_view name) {
  std::vector<std::string_view> names;
  for (Tonemap t : kAllTonemaps) names.push_back(toString(t));
  return spellingHint(name, names);
}

const char *toString(Tonemap tonemap) {
  switch (tonemap) {
  case Tonemap::None:
    return "none";
  case Tonemap::Reinhard:
    return "reinhard";
  case Tonemap::Aces:
    return "aces";
  case Tonemap::Neutral:
    return "neutral";
  }
  return "unknown";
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
  case MeshType::Triangles:
    return "triangles";
  }
  return "unknown";
}

const char *toString(WrapMode mode) {
  switch (mode) {
  case WrapMode::Repeat:
    return "repeat";
  case WrapMode::Mirror:
    return "mirror";
  case WrapMode::Clamp:
    return "clamp";
  case WrapMode::Border:
    return "border";
  }
  return "unknown";
}

const char *toString(TextureFilter filter) {
  switch (filter) {
  case TextureFilter::Nearest:
    return "nearest";
  case TextureFilter::Linear:
    return "linear";
  case TextureFilter::Trilinear:
    return "trilinear";
  }
  return "unknown";
}

const char *toString(BorderColor color) {
  switch (color) {
  case BorderColor::TransparentBlack:
    return "transparent";
  case BorderColor::OpaqueBlack:
    return "black";
  case BorderColor::OpaqueWhite:
    return "white";
  }
  return "unknown";
}

const char *toString(MappingProxy proxy) {
  switch (proxy) {
  case MappingProxy::Plane:
    return "plane";
  case MappingProxy::Cylinder:
    return "cylinder";
  case MappingProxy::Sphere:
    return "sphere";
  case MappingProxy::Box:
    return "box";
  }
  return "unknown";
}

const char *toString(MappingMethod method) {
  switch (method) {
  case MappingMethod::ProxyNormal:
    return "proxy_normal";
  case MappingMethod::ObjectNormal:
    return "object_normal";
  case MappingMethod::Centroid:
    return "centroid";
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
