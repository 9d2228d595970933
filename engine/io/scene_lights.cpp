#include "io/scene_lights.h"

#include <utility>

#include "io/scene_values.h"
#include "shading/shadow_views.h"

namespace sl {

namespace {

constexpr std::array kLightTypes = {LightType::Ambient, LightType::Directional, LightType::Point,
                                    LightType::Spot};

// Lights: `ambient` (Ia) applies to every type; the spot light has every other field.
constexpr std::string_view kAmbientLightFields[] = {"name", "type", "ambient"};
constexpr std::string_view kDirectionalLightFields[] = {
    "name", "type", "ambient", "diffuse", "specular", "direction", "shadows"};
constexpr std::string_view kPointLightFields[] = {"name",        "type",     "ambient",
                                                  "diffuse",     "specular", "position",
                                                  "attenuation", "range",    "shadows"};
constexpr std::string_view kSpotLightFields[] = {"name",     "type",     "ambient",   "diffuse",
                                                 "specular", "position", "direction", "attenuation",
                                                 "range",    "cutoff",   "exponent",  "shadows"};
constexpr std::string_view kShadowFields[] = {"resolution", "bias", "slope_bias", "pcf",
                                              "normal_offset"};

// Each type's fields.
constexpr std::pair<LightType, FieldNames> kLightTypeFields[] = {
    {LightType::Ambient, kAmbientLightFields},
    {LightType::Directional, kDirectionalLightFields},
    {LightType::Point, kPointLightFields},
    {LightType::Spot, kSpotLightFields}};

FieldNames lightFields(LightType type) {
  for (const auto &[t, fields] : kLightTypeFields)
    if (t == type) return fields;
  return {};
}

// "shadows": true, false, or an object of settings (which turns them on).
LightShadows readShadows(const JsonNode &n) {
  LightShadows s;
  if (n->is_boolean()) {
    s.enabled = readBool(n);
    return s;
  }
  if (!n->is_object())
    failAt(n, "must be true, false or an object {resolution, bias, slope_bias, pcf, "
              "normal_offset}, got " +
                  describeJson(*n));
  checkFields(n, kShadowFields);
  s.enabled = true;
  if (const JsonNode f = member(n, "resolution")) s.resolution = readIntegerIn(f, 16, 8192);
  if (const JsonNode f = member(n, "bias")) s.bias = readFloatAtLeast(f, 0.0);
  if (const JsonNode f = member(n, "slope_bias")) s.slopeBias = readFloatAtLeast(f, 0.0);
  if (const JsonNode f = member(n, "normal_offset")) s.normalOffset = readFloatAtLeast(f, 0.0);
  if (const JsonNode f = member(n, "pcf")) {
    s.pcf = readIntegerIn(f, 1, 7);
    if (s.pcf % 2 == 0) failAt(f, fmt::format("must be odd (1, 3, 5 or 7), got {}", s.pcf));
  }
  return s;
}

Light readLight(const JsonNode &n) {
  expectObject(n);
  const JsonNode typeNode = member(n, "type");
  if (!typeNode)
    failAt(typeNode, "missing; every light needs a type (ambient, directional, point or spot)");
  Light light;
  light.type = readEnum(typeNode, kLightTypes, "light type");
  checkFields(n, lightFields(light.type),
              {.otherVariants = kSpotLightFields,
               .variant = withArticle(fmt::format("{} light", toString(light.type)))});

  if (const JsonNode f = member(n, "name")) light.name = readString(f);
  if (const JsonNode f = member(n, "ambient")) light.ambient = readColor(f);
  if (const JsonNode f = member(n, "diffuse")) light.diffuse = readColor(f);
  if (const JsonNode f = member(n, "specular")) light.specular = readColor(f);
  if (const JsonNode f = member(n, "position")) light.position = readVec3(f);
  if (const JsonNode f = member(n, "direction")) light.direction = readDirection(f);
  if (const JsonNode f = member(n, "attenuation")) {
    const auto a = readArray<3>(f, "numbers (a, b, c)",
                                [](const JsonNode &c) { return readFloatAtLeast(c, 0.0); });
    if (!(double(a[0]) + a[1] + a[2] > 0.0)) failAt(f, "a + b + c must be > 0");
    light.attenuation = {a[0], a[1], a[2]};
  }
  if (const JsonNode f = member(n, "cutoff")) {
    const double cutoff = readFloatAtLeast(f, 0.0);
    if (!(readNumber(f) <= 180.0)) failAt(f, fmt::format("must be ≤ 180, got {}", readNumber(f)));
    light.cutoffDegrees = float(cutoff);
  }
  if (const JsonNode f = member(n, "exponent")) light.exponent = readFloatAtLeast(f, 0.0);
  if (const JsonNode f = member(n, "range")) light.range = readPositive(f);
  if (const JsonNode f = member(n, "shadows")) light.shadows = readShadows(f);
  return light;
}

} // namespace

std::vector<Light> readLights(const JsonNode &n) {
  expectArray(n);
  if (n->size() > gpu::kMaxLights)
    failAt(n, fmt::format("{} lights; at most {} are supported (gpu::kMaxLights)", n->size(),
                          gpu::kMaxLights));
  std::vector<Light> lights;
  std::uint32_t views = 0;
  for (std::size_t i = 0; i < n->size(); ++i) {
    lights.push_back(readLight(element(n, i)));
    const Light &l = lights.back();
    if (!l.shadows.enabled) continue;
    views += cubeShadows(l) ? gpu::kCubeShadowViews : 1u;
    if (views > gpu::kMaxShadowViews)
      failAt(member(element(n, i), "shadows"),
             fmt::format("too many shadow maps: {} views (a directional or spot light takes 1, a "
                         "point light or a spot wider than {}° takes 6); at most {}",
                         views, kMaxSpotShadowCutoff, gpu::kMaxShadowViews));
  }
  return lights;
}

} // namespace sl
