#include "io/scene_loader.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <span>
#include <sstream>
#include <unordered_set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "io/json_describe.h"
#include "core/log.h"
#include "io/gltf_import.h"
#include "io/gltf_scene.h"
#include "shading/shadow_views.h"
#include "texture/cube_faces.h"
#include "texture/procedural.h"
#include "texture/texture_image.h"

namespace sl {
namespace {

// ordered_json keeps the file's order, so materials keep their order and the first bad field in the
// file is the one reported.
using Json = nlohmann::ordered_json;
using Fields = std::span<const std::string_view>;

// Thrown while reading, caught at the API boundary (parseScene) and turned into an Error.
struct LoadError {
  std::string path; // e.g. "lights[2].attenuation"; empty for the whole file
  std::string problem;
};

[[noreturn]] void fail(std::string path, std::string problem) {
  throw LoadError{std::move(path), std::move(problem)};
}

// ---- field paths -------------------------------------------------------------------------------

bool isPlainKey(std::string_view key) {
  return !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
}

// `parent.key`, or `parent["odd key"]` for keys that would make the path ambiguous.
std::string keyPath(std::string_view parent, std::string_view key) {
  if (!isPlainKey(key)) return fmt::format("{}[{}]", parent, Json(std::string(key)).dump());
  return parent.empty() ? std::string(key) : fmt::format("{}.{}", parent, key);
}

std::string indexPath(std::string_view parent, std::size_t index) {
  return fmt::format("{}[{}]", parent, index);
}

// Follows the parser's events to know the path of the value being parsed: duplicate keys (which
// nlohmann would silently collapse) and number overflow (which it reports without a position) are
// then reported with their field path.
class ParsePath {
public:
  bool onEvent(Json::parse_event_t event, const Json &parsed) {
    using E = Json::parse_event_t;
    switch (event) {
    case E::object_start:
    case E::array_start:
      elementStarted();
      frames_.push_back({event == E::array_start, 0, {}, {}});
      break;
    case E::object_end:
    case E::array_end:
      frames_.pop_back();
      break;
    case E::key: {
      Frame &top = frames_.back();
      top.key = parsed.get<std::string>();
      if (!top.keys.insert(top.key).second) fail(currentValuePath(), "duplicate field");
      break;
    }
    case E::value:
      elementStarted();
      break;
    }
    return true;
  }

  // The path of the value the parser is at: the current key of the innermost object, or the next
  // element of the innermost array.
  std::string currentValuePath() const {
    std::string path;
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      const Frame &f = frames_[i];
      // An enclosing array's element has been counted when it started; the innermost array's
      // element being parsed has not.
      const std::size_t index = i + 1 < frames_.size() ? f.elements - 1 : f.elements;
      path = f.array ? indexPath(path, index) : keyPath(path, f.key);
    }
    return path;
  }

private:
  struct Frame {
    bool array;
    std::size_t elements; // arrays: elements started so far
    std::string key;      // objects: the key last read
    std::unordered_set<std::string> keys;
  };

  void elementStarted() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().elements;
  }
  std::vector<Frame> frames_;
};

// ---- describing values in messages -------------------------------------------------------------

std::string number(double v) { return fmt::format("{}", v); }

std::string describe(const Json &j) { return describeJson(j); }

std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// "; did you mean 'x'?" when one candidate is within two edits, else "".
template <class Names> std::string suggestion(std::string_view name, const Names &candidates) {
  std::string_view best;
  std::size_t bestDistance = 3;
  for (std::string_view c : candidates) {
    const std::size_t d = editDistance(name, c);
    if (d < bestDistance) best = c, bestDistance = d;
  }
  return best.empty() ? std::string() : fmt::format("; did you mean '{}'?", best);
}

std::string joinNames(Fields names) {
  std::string out;
  for (std::string_view n : names) out += (out.empty() ? "" : ", ") + std::string(n);
  return out;
}

// ---- a JSON value with its path ----------------------------------------------------------------

struct Node {
  const Json *json;
  std::string path;
  const Json &operator*() const { return *json; }
  const Json *operator->() const { return json; }
};

std::optional<Node> member(const Node &object, std::string_view key) {
  auto it = object->find(std::string(key));
  if (it == object->end()) return std::nullopt;
  return Node{&*it, keyPath(object.path, key)};
}

Node element(const Node &array, std::size_t index) {
  return Node{&(*array)[index], indexPath(array.path, index)};
}

void expectObject(const Node &n) {
  if (!n->is_object()) fail(n.path, "must be an object, got " + describe(*n));
}

void expectArray(const Node &n) {
  if (!n->is_array()) fail(n.path, "must be an array, got " + describe(*n));
}

// Every key of `object` must be in `allowed`. A key in `known` but not `allowed` belongs to another
// variant (light or mesh type) and is reported as not applying to `variant`.
void checkFields(const Node &object, Fields allowed, Fields known = {},
                 std::string_view variant = {}) {
  auto contains = [](Fields set, std::string_view key) {
    return std::find(set.begin(), set.end(), key) != set.end();
  };
  for (auto it = object->begin(); it != object->end(); ++it) {
    const std::string &key = it.key();
    if (contains(allowed, key)) continue;
    const std::string path = keyPath(object.path, key);
    if (contains(known, key)) fail(path, fmt::format("does not apply to {}", variant));
    std::string hint = suggestion(key, allowed);
    if (hint.empty()) hint = fmt::format("; expected one of: {}", joinNames(allowed));
    fail(path, "unknown field" + hint);
  }
}

// ---- scalars -----------------------------------------------------------------------------------

double readNumber(const Node &n) {
  if (!n->is_number()) fail(n.path, "must be a number, got " + describe(*n));
  const double v = n->get<double>();
  if (!std::isfinite(v)) fail(n.path, "must be a finite number, got " + number(v));
  return v;
}

// A number that is stored as a float: it must stay finite when narrowed.
double readFloatValue(const Node &n) {
  const double v = readNumber(n);
  if (std::fabs(v) > double(FLT_MAX))
    fail(n.path, fmt::format("is out of range of a 32-bit float (|x| ≤ {}), got {}", FLT_MAX, v));
  return v;
}

float readFloat(const Node &n) { return float(readFloatValue(n)); }

float readFloatAtLeast(const Node &n, double min) {
  const double v = readFloatValue(n);
  if (!(v >= min)) fail(n.path, fmt::format("must be ≥ {}, got {}", min, v));
  return float(v);
}

float readPositive(const Node &n) {
  const double v = readFloatValue(n);
  if (!(v > 0.0)) fail(n.path, fmt::format("must be > 0, got {}", v));
  if (float(v) == 0.0f) fail(n.path, fmt::format("is too small for a 32-bit float, got {}", v));
  return float(v);
}

// An integer, saturated to the int64 range so that the range check reports huge values.
std::int64_t readInteger(const Node &n) {
  if (n->is_number_unsigned()) {
    const std::uint64_t u = n->get<std::uint64_t>();
    return u > std::uint64_t(INT64_MAX) ? INT64_MAX : std::int64_t(u);
  }
  if (n->is_number_integer()) return n->get<std::int64_t>();
  if (n->is_number_float()) {
    // A float with an integral value (e.g. 800.0 from a tool that writes every number as a float)
    // is accepted.
    const double v = n->get<double>();
    if (std::isfinite(v) && v == std::floor(v)) {
      if (v >= 9.2e18) return INT64_MAX;
      if (v <= -9.2e18) return INT64_MIN;
      return std::int64_t(v);
    }
  }
  fail(n.path, "must be an integer, got " + describe(*n));
}

std::uint32_t readIntegerIn(const Node &n, std::int64_t min, std::int64_t max) {
  // The message shows the number as written, not as saturated.
  const std::int64_t v = readInteger(n);
  if (v < min) fail(n.path, fmt::format("must be ≥ {}, got {}", min, n->dump()));
  if (v > max) fail(n.path, fmt::format("must be ≤ {}, got {}", max, n->dump()));
  return std::uint32_t(v);
}

bool readBool(const Node &n) {
  if (!n->is_boolean()) fail(n.path, "must be true or false, got " + describe(*n));
  return n->get<bool>();
}

std::string readString(const Node &n) {
  if (!n->is_string()) fail(n.path, "must be a string, got " + describe(*n));
  return n->get<std::string>();
}

const char *toString(SpecularModel model) {
  return model == SpecularModel::Blinn ? "blinn" : "phong";
}

// A string naming one of `values` (by toString).
template <class Enum, std::size_t N>
Enum readEnum(const Node &n, const std::array<Enum, N> &values, std::string_view what) {
  const std::string name = readString(n);
  std::string expected;
  for (std::size_t i = 0; i < N; ++i) {
    if (name == toString(values[i])) return values[i];
    expected += fmt::format("{}{}", i == 0 ? "" : i + 1 == N ? " or " : ", ", toString(values[i]));
  }
  fail(n.path, fmt::format("unknown {} '{}'; expected {}", what, name, expected));
}

constexpr std::array kLightTypes = {LightType::Ambient, LightType::Directional, LightType::Point,
                                    LightType::Spot};
constexpr std::array kMeshTypes = {MeshType::Sphere, MeshType::Icosphere, MeshType::Plane,
                                   MeshType::Cube,   MeshType::Cylinder,  MeshType::Cone,
                                   MeshType::Torus};
constexpr std::array kShadingMethods = {ShadingMethod::Flat, ShadingMethod::Gouraud,
                                        ShadingMethod::Phong};
constexpr std::array kSpecularModels = {SpecularModel::Phong, SpecularModel::Blinn};

// ---- arrays ------------------------------------------------------------------------------------

// A JSON array of exactly N elements, each read by `read(Node)`.
template <std::size_t N, class Read>
auto readArray(const Node &n, std::string_view what, Read read) {
  if (!n->is_array() || n->size() != N)
    fail(n.path, fmt::format("must be an array of {} {}, got {}", N, what, describe(*n)));
  std::array<decltype(read(element(n, 0))), N> out;
  for (std::size_t i = 0; i < N; ++i) out[i] = read(element(n, i));
  return out;
}

glm::vec3 readVec3(const Node &n) {
  const auto a = readArray<3>(n, "numbers", readFloat);
  return {a[0], a[1], a[2]};
}

// Linear RGB, each channel ≥ 0 (no upper bound: intensities and coefficients may exceed 1).
glm::vec3 readColor(const Node &n) {
  const auto a =
      readArray<3>(n, "numbers (r, g, b)", [](const Node &c) { return readFloatAtLeast(c, 0.0); });
  return {a[0], a[1], a[2]};
}

// Normalised in double precision; a zero vector has no direction.
glm::vec3 readDirection(const Node &n) {
  const glm::vec3 d = readVec3(n);
  const double length = glm::length(glm::dvec3(d));
  if (!(length > 0.0) || !std::isfinite(length)) fail(n.path, "must not be zero-length");
  return normalizedDirection(d);
}

// ---- sections ----------------------------------------------------------------------------------

// The fields each object of the format may have.
constexpr std::string_view kSceneFields[] = {"comment",   "camera",  "output",     "lights",
                                             "materials", "objects", "environment"};
constexpr std::string_view kEnvironmentFields[] = {"type",  "zenith", "horizon",   "ground",
                                                   "image", "faces",  "intensity", "colorspace"};
constexpr std::string_view kSkyFields[] = {"type", "zenith", "horizon", "ground"};
constexpr std::string_view kImageEnvironmentFields[] = {"type", "image", "intensity", "colorspace"};
constexpr std::string_view kCubeEnvironmentFields[] = {"type", "faces", "intensity", "colorspace"};
constexpr std::string_view kRefractFields[] = {"amount", "ior"};
constexpr std::string_view kCameraFields[] = {"position", "target", "up",           "fov_y",
                                              "near",     "far",    "orthographic", "height"};
constexpr std::string_view kOutputFields[] = {"width", "height", "shading", "background",
                                              "samples"};
constexpr std::string_view kMaterialFields[] = {
    "ambient", "diffuse", "specular", "shininess", "specular_model", "reflect",
    "refract", "fresnel", "emissive", "texture",   "mapping"};
constexpr std::string_view kTextureFields[] = {"image",      "checker", "brick",    "uv_grid",
                                               "colorspace", "wrap",    "filter",   "anisotropy",
                                               "scale",      "offset",  "rotation", "border_color"};
constexpr std::string_view kCheckerFields[] = {"size", "colors", "resolution"};
constexpr std::string_view kBrickFields[] = {"rows", "columns", "colors", "mortar", "resolution"};
constexpr std::string_view kUvGridFields[] = {"cells", "resolution"};
constexpr std::string_view kMappingFields[] = {"proxy",  "method", "center", "axis",
                                               "radius", "height", "size",   "per_fragment"};
constexpr std::string_view kGltfMeshFields[] = {"type", "path", "lights"};
constexpr std::string_view kObjectFields[] = {"name",     "mesh",  "material", "position",
                                              "rotation", "scale", "shading"};
// Lights: `ambient` (Ia) applies to every type; the spot light has every other field.
constexpr std::string_view kAmbientLightFields[] = {"name", "type", "ambient"};
constexpr std::string_view kDirectionalLightFields[] = {
    "name", "type", "ambient", "diffuse", "specular", "direction", "shadows"};
constexpr std::string_view kPointLightFields[] = {"name",     "type",     "ambient",     "diffuse",
                                                  "specular", "position", "attenuation", "shadows"};
constexpr std::string_view kSpotLightFields[] = {"name",     "type",     "ambient",   "diffuse",
                                                 "specular", "position", "direction", "attenuation",
                                                 "cutoff",   "exponent", "shadows"};
constexpr std::string_view kShadowFields[] = {"resolution", "bias", "slope_bias", "pcf",
                                              "normal_offset"};
// Meshes: each type reads its own subset of these.
constexpr std::string_view kMeshFields[] = {"type", "radius",   "tube",  "height",
                                            "size", "segments", "rings", "subdivisions"};
constexpr std::string_view kSphereFields[] = {"type", "radius", "segments", "rings"};
constexpr std::string_view kIcosphereFields[] = {"type", "radius", "subdivisions"};
constexpr std::string_view kPlaneFields[] = {"type", "size", "subdivisions"};
constexpr std::string_view kCubeFields[] = {"type", "size"};
constexpr std::string_view kCylinderFields[] = {"type", "radius", "height", "segments"};
constexpr std::string_view kTorusFields[] = {"type", "radius", "tube", "segments", "rings"};

Camera readCamera(const Node &n) {
  expectObject(n);
  checkFields(n, kCameraFields);
  Camera camera;
  if (auto f = member(n, "position")) camera.position = readVec3(*f);
  if (auto f = member(n, "target")) camera.target = readVec3(*f);
  if (auto f = member(n, "up")) camera.up = readVec3(*f);
  if (auto f = member(n, "fov_y")) {
    const double fov = readNumber(*f);
    if (!(fov > 0.0)) fail(f->path, fmt::format("must be > 0, got {}", fov));
    if (!(fov < 180.0)) fail(f->path, fmt::format("must be < 180, got {}", fov));
    camera.fovYDegrees = float(fov);
  }
  if (auto f = member(n, "orthographic")) camera.orthographic = readBool(*f);
  if (auto f = member(n, "height")) camera.orthoHeight = readPositive(*f);
  if (auto f = member(n, "near")) camera.nearPlane = readPositive(*f);
  if (auto f = member(n, "far")) camera.farPlane = readFloat(*f);
  if (!(camera.farPlane > camera.nearPlane))
    fail(keyPath(n.path, "far"),
         fmt::format("must be > near ({}), got {}", camera.nearPlane, camera.farPlane));

  // In double, relative to the magnitudes involved, so that a view direction lost to float
  // rounding is caught too.
  const glm::dvec3 position(camera.position), forward = glm::dvec3(camera.target) - position;
  const double scale =
      std::max({1.0, glm::length(position), glm::length(glm::dvec3(camera.target))});
  if (!(glm::length(forward) > 1e-6 * scale))
    fail(keyPath(n.path, "target"), "must differ from camera.position");
  const glm::dvec3 up(camera.up);
  if (!(glm::length(up) > 0.0)) fail(keyPath(n.path, "up"), "must not be zero-length");
  const double sinAngle =
      glm::length(glm::cross(up, forward)) / (glm::length(up) * glm::length(forward));
  if (!(sinAngle > 1e-4))
    fail(keyPath(n.path, "up"),
         fmt::format("must not be parallel to the view direction (target − position){}",
                     member(n, "up") ? "" : "; the default [0, 1, 0] is, so give one"));
  return camera;
}

Output readOutput(const Node &n) {
  expectObject(n);
  checkFields(n, kOutputFields);
  Output output;
  if (auto f = member(n, "width")) output.width = readIntegerIn(*f, 1, kMaxImageExtent);
  if (auto f = member(n, "height")) output.height = readIntegerIn(*f, 1, kMaxImageExtent);
  if (auto f = member(n, "shading"))
    output.shading = readEnum(*f, kShadingMethods, "shading method");
  if (auto f = member(n, "background")) output.background = readColor(*f);
  if (auto f = member(n, "samples")) {
    output.samples = readIntegerIn(*f, 1, 64);
    // Vulkan sample counts are powers of two; which ones a device offers is checked at render time.
    if ((output.samples & (output.samples - 1)) != 0)
      fail(f->path,
           fmt::format("must be a power of two (1, 2, 4, 8, ...), got {}", output.samples));
  }
  return output;
}

Fields lightFields(LightType type) {
  switch (type) {
  case LightType::Ambient:
    return kAmbientLightFields;
  case LightType::Directional:
    return kDirectionalLightFields;
  case LightType::Point:
    return kPointLightFields;
  case LightType::Spot:
    return kSpotLightFields;
  }
  return {};
}

std::string withArticle(std::string_view noun) {
  const bool vowel =
      !noun.empty() && std::string_view("aeiou").find(noun[0]) != std::string_view::npos;
  return fmt::format("{} {}", vowel ? "an" : "a", noun);
}

// "shadows": true, false, or an object of settings (which turns them on).
LightShadows readShadows(const Node &n) {
  LightShadows s;
  if ((*n).is_boolean()) {
    s.enabled = readBool(n);
    return s;
  }
  if (!(*n).is_object())
    fail(n.path, "must be true, false or an object {resolution, bias, slope_bias, pcf, "
                 "normal_offset}, got " +
                     describe(*n));
  checkFields(n, kShadowFields);
  s.enabled = true;
  if (auto f = member(n, "resolution")) s.resolution = readIntegerIn(*f, 16, 8192);
  if (auto f = member(n, "bias")) s.bias = readFloatAtLeast(*f, 0.0);
  if (auto f = member(n, "slope_bias")) s.slopeBias = readFloatAtLeast(*f, 0.0);
  if (auto f = member(n, "normal_offset")) s.normalOffset = readFloatAtLeast(*f, 0.0);
  if (auto f = member(n, "pcf")) {
    s.pcf = readIntegerIn(*f, 1, 7);
    if (s.pcf % 2 == 0) fail(f->path, fmt::format("must be odd (1, 3, 5 or 7), got {}", s.pcf));
  }
  return s;
}

Light readLight(const Node &n) {
  expectObject(n);
  const std::optional<Node> typeNode = member(n, "type");
  if (!typeNode)
    fail(keyPath(n.path, "type"), "missing; every light needs a type (ambient, directional, point "
                                  "or spot)");
  Light light;
  light.type = readEnum(*typeNode, kLightTypes, "light type");
  checkFields(n, lightFields(light.type), kSpotLightFields,
              withArticle(fmt::format("{} light", toString(light.type))));

  if (auto f = member(n, "name")) light.name = readString(*f);
  if (auto f = member(n, "ambient")) light.ambient = readColor(*f);
  if (auto f = member(n, "diffuse")) light.diffuse = readColor(*f);
  if (auto f = member(n, "specular")) light.specular = readColor(*f);
  if (auto f = member(n, "position")) light.position = readVec3(*f);
  if (auto f = member(n, "direction")) light.direction = readDirection(*f);
  if (auto f = member(n, "attenuation")) {
    const auto a = readArray<3>(*f, "numbers (a, b, c)",
                                [](const Node &c) { return readFloatAtLeast(c, 0.0); });
    if (!(double(a[0]) + a[1] + a[2] > 0.0)) fail(f->path, "a + b + c must be > 0");
    light.attenuation = {a[0], a[1], a[2]};
  }
  if (auto f = member(n, "cutoff")) {
    const double cutoff = readFloatAtLeast(*f, 0.0);
    if (!(readNumber(*f) <= 180.0))
      fail(f->path, fmt::format("must be ≤ 180, got {}", readNumber(*f)));
    light.cutoffDegrees = float(cutoff);
  }
  if (auto f = member(n, "exponent")) light.exponent = readFloatAtLeast(*f, 0.0);
  if (auto f = member(n, "shadows")) light.shadows = readShadows(*f);
  return light;
}

std::vector<Light> readLights(const Node &n) {
  expectArray(n);
  if (n->size() > gpu::kMaxLights)
    fail(n.path, fmt::format("{} lights; at most {} are supported (gpu::kMaxLights)", n->size(),
                             gpu::kMaxLights));
  std::vector<Light> lights;
  std::uint32_t views = 0;
  for (std::size_t i = 0; i < n->size(); ++i) {
    lights.push_back(readLight(element(n, i)));
    const Light &l = lights.back();
    if (!l.shadows.enabled) continue;
    views += cubeShadows(l) ? gpu::kCubeShadowViews : 1u;
    if (views > gpu::kMaxShadowViews)
      fail(keyPath(element(n, i).path, "shadows"),
           fmt::format("too many shadow maps: {} views (a directional or spot light takes 1, a "
                       "point light or a spot wider than {}° takes 6); at most {}",
                       views, kMaxSpotShadowCutoff, gpu::kMaxShadowViews));
  }
  return lights;
}

// What reading needs beyond the JSON: where relative paths start, and the scene that images and
// imported meshes are added to.
struct Loading {
  std::filesystem::path dir;
  Scene *scene;
};

constexpr std::array kWrapModes = {WrapMode::Repeat, WrapMode::Mirror, WrapMode::Clamp,
                                   WrapMode::Border};
constexpr std::array kTextureFilters = {TextureFilter::Nearest, TextureFilter::Linear,
                                        TextureFilter::Trilinear};
constexpr std::array kBorderColors = {BorderColor::TransparentBlack, BorderColor::OpaqueBlack,
                                      BorderColor::OpaqueWhite};
constexpr std::array kProxies = {MappingProxy::Plane, MappingProxy::Cylinder, MappingProxy::Sphere,
                                 MappingProxy::Box};
constexpr std::array kMethods = {MappingMethod::ProxyNormal, MappingMethod::ObjectNormal,
                                 MappingMethod::Centroid};

// Procedural images: small integers, so that a typo cannot ask for a gigabyte.
std::uint32_t readResolution(const Node &n) {
  const std::uint32_t r = readIntegerIn(n, 1, 4096);
  return r;
}

std::array<glm::vec3, 2> readTwoColors(const Node &n) {
  const auto c = readArray<2>(n, "colours", readColor);
  return {c[0], c[1]};
}

TextureImage readProcedural(const Node &n, std::string_view kind) {
  expectObject(n);
  Result<TextureImage> image = Error{};
  if (kind == "checker") {
    checkFields(n, kCheckerFields);
    std::uint32_t squares = 8, resolution = 256;
    glm::vec3 a(1.0f), b(0.0f);
    if (auto f = member(n, "size")) squares = readIntegerIn(*f, 1, 1024);
    if (auto f = member(n, "colors")) {
      const auto c = readTwoColors(*f);
      a = c[0], b = c[1];
    }
    if (auto f = member(n, "resolution")) resolution = readResolution(*f);
    image = makeChecker(squares, a, b, resolution);
  } else if (kind == "brick") {
    checkFields(n, kBrickFields);
    BrickDesc d;
    if (auto f = member(n, "rows")) d.rows = readIntegerIn(*f, 1, 256);
    if (auto f = member(n, "columns")) d.columns = readIntegerIn(*f, 1, 256);
    if (auto f = member(n, "colors")) {
      const auto c = readTwoColors(*f);
      d.brick = c[0], d.mortar = c[1];
    }
    if (auto f = member(n, "mortar")) {
      d.mortarWidth = readPositive(*f);
      if (!(d.mortarWidth < 0.5f)) fail(f->path, "must be < 0.5 (a fraction of the texture side)");
    }
    if (auto f = member(n, "resolution")) d.resolution = readResolution(*f);
    image = makeBrick(d);
  } else {
    checkFields(n, kUvGridFields);
    std::uint32_t cells = 8, resolution = 512;
    if (auto f = member(n, "cells")) cells = readIntegerIn(*f, 1, 256);
    if (auto f = member(n, "resolution")) resolution = readResolution(*f);
    image = makeUvGrid(cells, resolution);
  }
  if (!image) fail(n.path, image.error().message);
  return std::move(*image);
}

TextureRef readTexture(const Node &n, Loading &in) {
  expectObject(n);
  checkFields(n, kTextureFields);
  TextureRef t;
  const char *sources[] = {"image", "checker", "brick", "uv_grid"};
  const char *source = nullptr;
  for (const char *s : sources)
    if (member(n, s)) {
      if (source)
        fail(keyPath(n.path, s),
             fmt::format("a texture has one source; it already has \"{}\"", source));
      source = s;
    }
  if (!source) fail(n.path, "needs a source: \"image\", \"checker\", \"brick\" or \"uv_grid\"");
  bool colour = true;
  if (auto f = member(n, "colorspace")) {
    const std::string cs = readString(*f);
    if (cs != "srgb" && cs != "linear")
      fail(f->path, fmt::format("must be \"srgb\" or \"linear\", got '{}'", cs));
    colour = cs == "srgb";
  }
  const Node src = *member(n, source);
  TextureImage image;
  if (std::string_view(source) == "image") {
    const std::string file = readString(src);
    if (file.empty()) fail(src.path, "must not be empty");
    Result<TextureImage> loaded = loadTextureImage(in.dir / file, colour);
    if (!loaded) fail(src.path, loaded.error().message);
    image = std::move(*loaded);
  } else {
    image = readProcedural(src, source);
    Json fields = Json::object();
    fields[source] = *src;
    image.source = fields.dump();
  }
  t.image = std::uint32_t(in.scene->images.size());
  in.scene->images.push_back(std::move(image));
  if (auto f = member(n, "wrap")) {
    if ((*f)->is_string()) {
      const WrapMode w = readEnum(*f, kWrapModes, "wrap mode");
      t.wrap = {w, w};
    } else {
      const auto w = readArray<2>(*f, "wrap modes (u, v)", [](const Node &c) {
        return readEnum(c, kWrapModes, "wrap mode");
      });
      t.wrap = {w[0], w[1]};
    }
  }
  if (auto f = member(n, "filter")) t.filter = readEnum(*f, kTextureFilters, "filter");
  if (auto f = member(n, "anisotropy")) {
    t.anisotropy = readFloatAtLeast(*f, 1.0);
    if (!(t.anisotropy <= 16.0f)) fail(f->path, fmt::format("must be ≤ 16, got {}", t.anisotropy));
  }
  if (auto f = member(n, "scale")) {
    const auto s = readArray<2>(*f, "numbers (u, v)", readFloat);
    if (s[0] == 0.0f || s[1] == 0.0f) fail(f->path, "must be non-zero");
    if (!(std::fabs(s[0]) <= 1e6f && std::fabs(s[1]) <= 1e6f))
      fail(f->path, "magnitude must be ≤ 1e6");
    t.scale = {s[0], s[1]};
  }
  if (auto f = member(n, "offset")) {
    const auto o = readArray<2>(*f, "numbers (u, v)", readFloat);
    if (!(std::fabs(o[0]) <= 1e7f && std::fabs(o[1]) <= 1e7f))
      fail(f->path, "magnitude must be ≤ 1e7");
    t.offset = {o[0], o[1]};
  }
  if (auto f = member(n, "rotation")) t.rotation = float(glm::radians(readFloatValue(*f)));
  if (auto f = member(n, "border_color")) t.border = readEnum(*f, kBorderColors, "border colour");
  return t;
}

Mapping readMapping(const Node &n) {
  expectObject(n);
  checkFields(n, kMappingFields);
  Mapping m;
  if (auto f = member(n, "proxy")) m.proxy = readEnum(*f, kProxies, "proxy");
  if (auto f = member(n, "method")) m.method = readEnum(*f, kMethods, "mapping method");
  if (auto f = member(n, "center")) m.center = readVec3(*f);
  if (auto f = member(n, "axis")) m.axis = readDirection(*f);
  if (auto f = member(n, "radius")) m.radius = readPositive(*f);
  if (auto f = member(n, "height")) m.height = readPositive(*f);
  if (auto f = member(n, "size")) {
    const auto s = readArray<2>(*f, "numbers (u, v)", readPositive);
    m.size = {s[0], s[1]};
  }
  if (auto f = member(n, "per_fragment")) {
    m.perFragment = readBool(*f);
    if (m.perFragment && m.method != MappingMethod::Centroid)
      fail(f->path, "only the centroid method runs per fragment (the others need the ray–proxy "
                    "intersection, done per vertex)");
    if (m.perFragment && m.proxy == MappingProxy::Box)
      fail(f->path, "per-fragment mapping supports the plane, cylinder and sphere proxies");
  }
  return m;
}

Material readMaterialBody(const Node &n, std::string name, Loading &in) {
  expectObject(n);
  checkFields(n, kMaterialFields);
  Material m;
  m.name = std::move(name);
  if (auto f = member(n, "ambient")) m.ambient = readColor(*f);
  if (auto f = member(n, "diffuse")) m.diffuse = readColor(*f);
  if (auto f = member(n, "specular")) m.specular = readColor(*f);
  if (auto f = member(n, "shininess")) m.shininess = readFloatAtLeast(*f, 0.0);
  if (auto f = member(n, "specular_model"))
    m.specularModel = readEnum(*f, kSpecularModels, "specular model");
  auto unit = [](const Node &f) {
    const float v = readFloatAtLeast(f, 0.0);
    if (!(v <= 1.0f)) fail(f.path, fmt::format("must be ≤ 1, got {}", v));
    return v;
  };
  if (auto f = member(n, "reflect")) m.reflect = unit(*f);
  if (auto f = member(n, "refract")) {
    expectObject(*f);
    checkFields(*f, kRefractFields);
    m.refractAmount = 1.0f;
    if (auto a = member(*f, "amount")) m.refractAmount = unit(*a);
    if (auto i = member(*f, "ior")) {
      m.ior = readPositive(*i);
      if (!(m.ior <= 10.0f)) fail(i->path, fmt::format("must be ≤ 10, got {}", m.ior));
    }
  }
  if (auto f = member(n, "fresnel")) m.fresnel = readBool(*f);
  if (auto f = member(n, "emissive")) m.emissive = readColor(*f);
  if (auto f = member(n, "texture")) m.texture = readTexture(*f, in);
  if (auto f = member(n, "mapping")) {
    if (!m.texture) fail(f->path, "needs a texture (the mapping generates its coordinates)");
    m.texture->mapping = readMapping(*f);
  }
  return m;
}

// Named materials and where they are in Scene::materials.
using MaterialIndex = std::map<std::string, std::uint32_t, std::less<>>;

void readMaterials(const Node &n, std::vector<Material> &materials, MaterialIndex &index,
                   Loading &in) {
  if (!n->is_object())
    fail(n.path, "must be an object mapping material names to materials, got " + describe(*n));
  for (auto it = n->begin(); it != n->end(); ++it) {
    const Node body{&it.value(), keyPath(n.path, it.key())};
    if (it.key().empty()) fail(body.path, "material names must not be empty");
    index.emplace(it.key(), std::uint32_t(materials.size()));
    materials.push_back(readMaterialBody(body, it.key(), in));
  }
}

// Triangles the generator makes (an upper bound where poles or caps make fewer).
std::uint64_t triangleCount(const MeshDesc &m) {
  using U = std::uint64_t;
  switch (m.type) {
  case MeshType::Sphere:
    return 2 * U(m.segments) * m.rings;
  case MeshType::Icosphere:
    return 20 * (U(1) << (2 * m.subdivisions));
  case MeshType::Plane:
    return 2 * U(m.planeSubdivisions.x) * m.planeSubdivisions.y;
  case MeshType::Cube:
    return 12;
  case MeshType::Cylinder:
    return 4 * U(m.segments);
  case MeshType::Cone:
    return 2 * U(m.segments);
  case MeshType::Torus:
    return 2 * U(m.segments) * m.rings;
  case MeshType::Triangles: // file meshes: the importer enforces the limit
    return 0;
  }
  return 0;
}

Fields meshFields(MeshType type) {
  switch (type) {
  case MeshType::Sphere:
    return kSphereFields;
  case MeshType::Icosphere:
    return kIcosphereFields;
  case MeshType::Plane:
    return kPlaneFields;
  case MeshType::Cube:
    return kCubeFields;
  case MeshType::Cylinder:
  case MeshType::Cone:
    return kCylinderFields;
  case MeshType::Torus:
    return kTorusFields;
  case MeshType::Triangles: // not a type a scene file names ("gltf" is read separately)
    return {};
  }
  return {};
}

MeshDesc readMesh(const Node &n) {
  expectObject(n);
  const std::optional<Node> typeNode = member(n, "type");
  if (!typeNode)
    fail(keyPath(n.path, "type"), "missing; every mesh needs a type (sphere, icosphere, plane, "
                                  "cube, cylinder, cone, torus, or gltf with a path)");
  MeshDesc mesh;
  mesh.type = readEnum(*typeNode, kMeshTypes, "mesh type");
  checkFields(n, meshFields(mesh.type), kMeshFields,
              withArticle(fmt::format("{} mesh", toString(mesh.type))));

  const std::uint32_t minRings = mesh.type == MeshType::Torus ? 3 : 2;
  if (auto f = member(n, "radius")) mesh.radius = readPositive(*f);
  if (auto f = member(n, "tube")) mesh.tube = readPositive(*f);
  if (auto f = member(n, "height")) mesh.height = readPositive(*f);
  if (auto f = member(n, "segments")) mesh.segments = readIntegerIn(*f, 3, kMaxTessellation);
  if (auto f = member(n, "rings")) mesh.rings = readIntegerIn(*f, minRings, kMaxTessellation);
  if (mesh.type == MeshType::Plane) {
    if (auto f = member(n, "size")) {
      const auto s = readArray<2>(*f, "numbers (x, z)", readPositive);
      mesh.planeSize = {s[0], s[1]};
    }
    if (auto f = member(n, "subdivisions")) {
      const auto s = readArray<2>(*f, "integers (x, z)", [](const Node &c) {
        return readIntegerIn(c, 1, kMaxTessellation);
      });
      mesh.planeSubdivisions = {s[0], s[1]};
    }
  } else {
    if (auto f = member(n, "size")) mesh.size = readPositive(*f);
    if (auto f = member(n, "subdivisions"))
      mesh.subdivisions = readIntegerIn(*f, 0, kMaxIcosphereSubdivisions);
  }

  const std::uint64_t triangles = triangleCount(mesh);
  if (triangles > kMaxTrianglesPerObject)
    fail(n.path, fmt::format("would have {} triangles; at most {} per object are supported",
                             triangles, kMaxTrianglesPerObject));
  return mesh;
}

glm::vec3 readScale(const Node &n) {
  const auto s = readArray<3>(n, "numbers", [](const Node &c) {
    const double v = readFloatValue(c);
    if (v == 0.0) fail(c.path, "must be non-zero (a zero scale has no inverse)");
    if (!(std::fabs(v) >= kMinScaleMagnitude && std::fabs(v) <= kMaxScaleMagnitude))
      fail(c.path, fmt::format("magnitude must be in [{:g}, {:g}], got {}", kMinScaleMagnitude,
                               kMaxScaleMagnitude, v));
    return float(v);
  });
  return {s[0], s[1], s[2]};
}

// Resolves "material": a name, an inline material, or (absent) the material named "default", which
// is created when the file defines none.
std::uint32_t readObjectMaterial(const Node &object, std::vector<Material> &materials,
                                 MaterialIndex &index, Loading &in) {
  const std::optional<Node> f = member(object, "material");
  if (!f) {
    auto [it, added] = index.emplace("default", std::uint32_t(materials.size()));
    if (added) materials.push_back(Material{.name = "default"});
    return it->second;
  }
  if ((*f)->is_string()) {
    const std::string name = readString(*f);
    auto it = index.find(name);
    if (it == index.end()) {
      std::vector<std::string_view> names;
      for (const auto &[n, i] : index) names.push_back(n);
      fail(f->path, fmt::format("unknown material '{}'{}", name, suggestion(name, names)));
    }
    return it->second;
  }
  if (!(*f)->is_object())
    fail(f->path, "must be a material name or a material object, got " + describe(**f));
  materials.push_back(readMaterialBody(*f, f->path, in));
  return std::uint32_t(materials.size() - 1);
}

Transform readTransform(const Node &n) {
  Transform t;
  if (auto f = member(n, "position")) t.position = readVec3(*f);
  if (auto f = member(n, "rotation")) t.rotationDegrees = readVec3(*f);
  if (auto f = member(n, "scale")) t.scale = readScale(*f);
  return t;
}

// An object whose mesh is a glTF file becomes one object per imported primitive, placed by the
// object's transform on top of the file's node hierarchy. Imported materials are used unless the
// scene defines a material of the same name (which overrides them) or the object names one.
void readGltfObject(const Node &n, const Node &mesh, Loading &in, MaterialIndex &index) {
  checkFields(mesh, kGltfMeshFields);
  const std::optional<Node> pathNode = member(mesh, "path");
  if (!pathNode) fail(keyPath(mesh.path, "path"), "missing; a gltf mesh needs the file's path");
  const std::string file = readString(*pathNode);
  if (file.empty()) fail(pathNode->path, "must not be empty");
  Result<GltfModel> model = importGltf(in.dir / file);
  if (!model) fail(pathNode->path, model.error().message);
  for (const std::string &w : model->warnings) log::warn("{}: {}", (in.dir / file).string(), w);
  Scene &scene = *in.scene;
  ModelPlacement placement{.file = in.dir / file};
  if (auto f = member(mesh, "lights")) placement.lightsImported = readBool(*f);
  if (auto f = member(n, "name")) placement.name = readString(*f);
  if (member(n, "material")) placement.material = readObjectMaterial(n, scene.materials, index, in);
  if (auto f = member(n, "shading"))
    placement.shading = readEnum(*f, kShadingMethods, "shading method");
  const Transform transform = readTransform(n);
  appendModel(scene, std::move(model->scene), std::move(placement), transform,
              [&](const std::string &materialName) -> std::optional<std::uint32_t> {
                auto it = index.find(materialName);
                if (it == index.end()) return std::nullopt;
                return it->second;
              });
}

void readObject(const Node &n, Loading &in, MaterialIndex &index) {
  expectObject(n);
  checkFields(n, kObjectFields);
  const std::optional<Node> mesh = member(n, "mesh");
  if (!mesh) fail(keyPath(n.path, "mesh"), "missing; every object needs a mesh");
  if (mesh->json->is_object()) {
    auto type = member(*mesh, "type");
    if (type && (*type)->is_string() && (*type)->get<std::string>() == "gltf")
      return readGltfObject(n, *mesh, in, index);
  }
  Object object;
  if (auto f = member(n, "name")) object.name = readString(*f);
  object.mesh = readMesh(*mesh);
  object.material = readObjectMaterial(n, in.scene->materials, index, in);
  object.transform = readTransform(n);
  if (auto f = member(n, "shading"))
    object.shading = readEnum(*f, kShadingMethods, "shading method");
  in.scene->objects.push_back(std::move(object));
}

// A cube environment's six face files (cube_faces.h), resampled into the equirectangular image
// every image environment uses, so that the GPU and the CPU reference sample one kind of image.
// The image's source records the faces, for the scene writer.
TextureImage readCubeFaces(const Node &env, const std::filesystem::path &dir, bool colour) {
  const std::optional<Node> faces = member(env, "faces");
  if (!faces)
    fail(keyPath(env.path, "faces"),
         "missing; an object naming the six face files px, nx, py, ny, pz, nz");
  expectObject(*faces);
  checkFields(*faces, kCubeFaceNames);
  std::array<TextureImage, 6> images;
  std::array<std::filesystem::path, 6> paths;
  std::array<std::string, 6> facePaths;
  for (std::size_t k = 0; k < kCubeFaceNames.size(); ++k) {
    facePaths[k] = keyPath(faces->path, kCubeFaceNames[k]);
    const std::optional<Node> file = member(*faces, kCubeFaceNames[k]);
    if (!file) fail(facePaths[k], "missing; the cube needs all six faces px, nx, py, ny, pz, nz");
    const std::string name = readString(*file);
    if (name.empty()) fail(file->path, "must not be empty");
    paths[k] = dir / name;
    Result<TextureImage> loaded = loadTextureImage(paths[k], colour);
    if (!loaded) fail(file->path, loaded.error().message);
    images[k] = std::move(*loaded);
  }
  if (auto problem = checkCubeFaces(images))
    fail(facePaths[std::size_t(problem->face)], problem->message);
  Result<TextureImage> equirect = cubeFacesToEquirect(images);
  if (!equirect) fail(faces->path, equirect.error().message);
  equirect->source = cubeFacesSource(paths, colour);
  return std::move(*equirect);
}

Scene readScene(const Json &json, const std::filesystem::path &dir) {
  const Node root{&json, ""};
  if (!json.is_object()) fail("", "a scene must be a JSON object, got " + describe(json));
  checkFields(root, kSceneFields);
  Scene scene;
  Loading in{dir, &scene};
  if (auto f = member(root, "comment")) readString(*f);
  if (auto f = member(root, "camera")) scene.camera = readCamera(*f);
  if (auto f = member(root, "output")) scene.output = readOutput(*f);
  if (auto f = member(root, "lights")) scene.lights = readLights(*f);
  if (auto f = member(root, "environment")) {
    expectObject(*f);
    auto type = member(*f, "type");
    if (!type)
      fail(keyPath(f->path, "type"), "missing; \"sky\" (the procedural sky), \"image\" (an "
                                     "equirectangular image) or \"cube\" (six cube faces)");
    const std::string kind = (*type)->is_string() ? (*type)->get<std::string>() : "";
    if (kind != "sky" && kind != "image" && kind != "cube")
      fail(type->path, "must be \"sky\", \"image\" or \"cube\", got " + describe(**type));
    const bool cube = kind == "cube";
    const bool image = kind == "image" || cube;
    checkFields(*f,
                cube    ? Fields(kCubeEnvironmentFields)
                : image ? Fields(kImageEnvironmentFields)
                        : Fields(kSkyFields),
                kEnvironmentFields,
                cube    ? "a cube environment"
                : image ? "an image environment"
                        : "the sky");
    scene.environment.enabled = true;
    if (auto c = member(*f, "zenith")) scene.environment.zenith = readColor(*c);
    if (auto c = member(*f, "horizon")) scene.environment.horizon = readColor(*c);
    if (auto c = member(*f, "ground")) scene.environment.ground = readColor(*c);
    if (image) {
      scene.environment.type = EnvironmentType::Image;
      bool colour = true;
      if (auto cs = member(*f, "colorspace")) {
        const std::string v = readString(*cs);
        if (v != "srgb" && v != "linear")
          fail(cs->path, fmt::format("must be \"srgb\" or \"linear\", got '{}'", v));
        colour = v == "srgb";
      }
      TextureImage pixels;
      if (cube) {
        pixels = readCubeFaces(*f, dir, colour);
      } else {
        const std::optional<Node> file = member(*f, "image");
        if (!file) fail(keyPath(f->path, "image"), "missing; the equirectangular image's file");
        const std::string name = readString(*file);
        if (name.empty()) fail(file->path, "must not be empty");
        Result<TextureImage> loaded = loadTextureImage(dir / name, colour);
        if (!loaded) fail(file->path, loaded.error().message);
        pixels = std::move(*loaded);
      }
      scene.environment.image = std::uint32_t(scene.images.size());
      scene.images.push_back(std::move(pixels));
      if (auto i = member(*f, "intensity")) scene.environment.intensity = readFloatAtLeast(*i, 0.0);
    }
  }
  MaterialIndex index;
  if (auto f = member(root, "materials")) readMaterials(*f, scene.materials, index, in);
  if (auto f = member(root, "objects")) {
    expectArray(*f);
    for (std::size_t i = 0; i < (*f)->size(); ++i) readObject(element(*f, i), in, index);
  }
  return scene;
}

// ---- messages ----------------------------------------------------------------------------------

// Messages are one line whatever the file name, keys or strings contain.
std::string oneLine(std::string_view text) {
  std::string out;
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n')
      out += "\\n";
    else if (c == '\r')
      out += "\\r";
    else if (c == '\t')
      out += "\\t";
    else if (u < 0x20 || u == 0x7f)
      out += fmt::format("\\x{:02x}", u);
    else
      out += c;
  }
  return out;
}

Error makeError(const std::filesystem::path &source, std::string_view path,
                std::string_view problem) {
  const std::string file = source.string();
  return Error{oneLine(path.empty() ? fmt::format("{}: {}", file, problem)
                                    : fmt::format("{}: {}: {}", file, path, problem))};
}

// nlohmann's messages start with "[json.exception.parse_error.101] ".
std::string_view withoutExceptionId(std::string_view what) {
  if (!what.empty() && what[0] == '[') {
    const std::size_t end = what.find("] ");
    if (end != std::string_view::npos) what.remove_prefix(end + 2);
  }
  return what;
}

} // namespace

Result<Scene> parseScene(std::string_view text, const std::filesystem::path &source) {
  ParsePath parsePath;
  try {
    const Json json = Json::parse(
        text.begin(), text.end(),
        [&](int, Json::parse_event_t event, Json &parsed) {
          return parsePath.onEvent(event, parsed);
        },
        /*allow_exceptions=*/true, /*ignore_comments=*/true);
    Scene scene = readScene(json, source.parent_path());
    scene.source = source;
    return scene;
  } catch (const LoadError &e) {
    return makeError(source, e.path, e.problem);
  } catch (const Json::parse_error &e) {
    return makeError(source, "", withoutExceptionId(e.what()));
  } catch (const Json::out_of_range &e) {
    // Number overflow while parsing (1e999): nlohmann gives no position, the parse path does.
    return makeError(source, parsePath.currentValuePath(),
                     fmt::format("not a finite number ({})", withoutExceptionId(e.what())));
  } catch (const std::exception &e) {
    return makeError(source, "", e.what());
  }
}

glm::vec3 normalizedDirection(glm::vec3 v) {
  const glm::dvec3 d(v);
  return glm::vec3(d / glm::length(d));
}

Result<Scene> loadSceneFile(const std::filesystem::path &path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    return makeError(path, "", "cannot open: is a directory");
  std::ifstream file(path, std::ios::binary);
  if (!file) return makeError(path, "", fmt::format("cannot open: {}", std::strerror(errno)));
  std::ostringstream text;
  text << file.rdbuf();
  if (file.bad()) return makeError(path, "", fmt::format("cannot open: {}", std::strerror(errno)));
  return parseScene(text.str(), path);
}

} // namespace sl
