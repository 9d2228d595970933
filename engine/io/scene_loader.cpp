#include "io/scene_loader.h"

// The file's top level, its camera and output; the other sections are read by scene_lights,
// scene_materials, scene_objects and scene_environment, on the values of scene_values and the
// JSON-with-path layer of json_reader.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "io/scene_environment.h"
#include "io/scene_lights.h"
#include "io/scene_materials.h"
#include "io/scene_objects.h"
#include "io/scene_overrides.h"
#include "io/scene_values.h"

namespace sl {
namespace {

// The fields each object of the format may have.
constexpr std::string_view kSceneFields[] = {"comment",   "camera",  "output",     "lights",
                                             "materials", "objects", "environment"};
constexpr std::string_view kCameraFields[] = {"position", "target", "up",           "fov_y",
                                              "near",     "far",    "orthographic", "height"};
constexpr std::string_view kOutputFields[] = {"width",   "height",   "shading", "background",
                                              "samples", "exposure", "tonemap", "light_threshold"};

// In double, relative to the magnitudes involved, so that a view direction lost to float
// rounding is caught too.
void checkViewDirection(const JsonNode &n, const Camera &camera) {
  const glm::dvec3 position(camera.position), forward = glm::dvec3(camera.target) - position;
  const double scale =
      std::max({1.0, glm::length(position), glm::length(glm::dvec3(camera.target))});
  if (!(glm::length(forward) > 1e-6 * scale))
    failAt(member(n, "target"), "must differ from camera.position");
  const glm::dvec3 up(camera.up);
  const JsonNode upNode = member(n, "up");
  if (!(glm::length(up) > 0.0)) failAt(upNode, "must not be zero-length");
  const double sinAngle =
      glm::length(glm::cross(up, forward)) / (glm::length(up) * glm::length(forward));
  if (!(sinAngle > 1e-4))
    failAt(upNode, fmt::format("must not be parallel to the view direction (target − position){}",
                               upNode ? "" : "; the default [0, 1, 0] is, so give one"));
}

Camera readCamera(const JsonNode &n) {
  checkFields(n, kCameraFields);
  Camera camera;
  if (const JsonNode f = member(n, "position")) camera.position = readVec3(f);
  if (const JsonNode f = member(n, "target")) camera.target = readVec3(f);
  if (const JsonNode f = member(n, "up")) camera.up = readVec3(f);
  if (const JsonNode f = member(n, "fov_y")) {
    const double fov = readNumber(f);
    if (!(fov > 0.0)) failAt(f, fmt::format("must be > 0, got {}", fov));
    if (!(fov < 180.0)) failAt(f, fmt::format("must be < 180, got {}", fov));
    camera.fovYDegrees = float(fov);
  }
  if (const JsonNode f = member(n, "orthographic")) camera.orthographic = readBool(f);
  if (const JsonNode f = member(n, "height")) camera.orthoHeight = readPositive(f);
  if (const JsonNode f = member(n, "near")) camera.nearPlane = readPositive(f);
  if (const JsonNode f = member(n, "far")) camera.farPlane = readFloat(f);
  if (!(camera.farPlane > camera.nearPlane))
    failAt(member(n, "far"),
           fmt::format("must be > near ({}), got {}", camera.nearPlane, camera.farPlane));
  checkViewDirection(n, camera);
  return camera;
}

Output readOutput(const JsonNode &n) {
  checkFields(n, kOutputFields);
  Output output;
  if (const JsonNode f = member(n, "width")) output.width = readIntegerIn(f, 1, kMaxImageExtent);
  if (const JsonNode f = member(n, "height")) output.height = readIntegerIn(f, 1, kMaxImageExtent);
  if (const JsonNode f = member(n, "shading"))
    output.shading = readEnum(f, kShadingMethods, "shading method");
  if (const JsonNode f = member(n, "background")) output.background = readColor(f);
  if (const JsonNode f = member(n, "samples")) {
    output.samples = readIntegerIn(f, 1, 64);
    // Vulkan sample counts are powers of two; which ones a device offers is checked at render time.
    if ((output.samples & (output.samples - 1)) != 0)
      failAt(f, fmt::format("must be a power of two (1, 2, 4, 8, ...), got {}", output.samples));
  }
  if (const JsonNode f = member(n, "exposure")) output.exposure = readExposure(f);
  if (const JsonNode f = member(n, "tonemap")) output.tonemap = readTonemap(f);
  if (const JsonNode f = member(n, "light_threshold")) {
    // Above 1 a light would be skipped even where it alone lights a surface fully: no use.
    output.lightThreshold = readFloatAtLeast(f, 0.0);
    if (!(readNumber(f) <= 1.0))
      failAt(f, fmt::format("must be in [0, 1] (a radiance per channel), got {}", readNumber(f)));
  }
  return output;
}

Scene readScene(const JsonNode &root, const std::filesystem::path &dir,
                const LoadOptions &options) {
  if (!root->is_object()) failAt("", "a scene must be a JSON object, got " + describeJson(*root));
  checkFields(root, kSceneFields);
  Scene scene;
  SceneLoading in{dir, &scene, options};
  if (const JsonNode f = member(root, "comment")) readString(f);
  if (const JsonNode f = member(root, "camera")) scene.camera = readCamera(f);
  if (const JsonNode f = member(root, "output")) scene.output = readOutput(f);
  if (const JsonNode f = member(root, "lights")) scene.lights = readLights(f);
  if (const JsonNode f = member(root, "environment")) scene.environment = readEnvironment(f, in);
  MaterialIndex index;
  if (const JsonNode f = member(root, "materials")) readMaterials(f, scene.materials, index, in);
  if (const JsonNode f = member(root, "objects")) {
    expectArray(f);
    for (std::size_t i = 0; i < f->size(); ++i) readObject(element(f, i), in, index);
  }
  return scene;
}

// The document with the -D overrides applied, read; a problem the loader finds is worded so
// that the user sees it came from an override (blameOverrides).
Scene readOverridden(const JsonNode &root, std::span<const SceneOverride> overrides,
                     const std::filesystem::path &source, const LoadOptions &options) {
  nlohmann::ordered_json changed = *root;
  if (Result<void> ok = applyOverrides(changed, overrides, source); !ok) throw ok.error();
  try {
    return readScene(JsonNode{&changed, "", root.style}, source.parent_path(), options);
  } catch (const JsonError &e) {
    throw blameOverrides(fileError(source, e.path, e.problem), overrides, source);
  } catch (const Error &e) {
    throw blameOverrides(e, overrides, source);
  }
}

} // namespace

Result<Scene> parseScene(std::string_view text, const std::filesystem::path &source,
                         const LoadOptions &options) {
  Result<std::vector<SceneOverride>> overrides = parseOverrides(options.overrides);
  if (!overrides) return overrides.error();
  Scene scene;
  Result<void> read = readJsonText(text, source, [&](const JsonNode &root) {
    // A document that is not an object gets the loader's own message.
    scene = overrides->empty() || !root->is_object()
                ? readScene(root, source.parent_path(), options)
                : readOverridden(root, *overrides, source, options);
  });
  if (!read) return read.error();
  scene.source = source;
  return scene;
}

glm::vec3 normalizedDirection(glm::vec3 v) {
  const glm::dvec3 d(v);
  return glm::vec3(d / glm::length(d));
}

Result<Scene> loadSceneFile(const std::filesystem::path &path, const LoadOptions &options) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    return fileError(path, "", "cannot open: is a directory");
  std::ifstream file(path, std::ios::binary);
  if (!file) return fileError(path, "", fmt::format("cannot open: {}", std::strerror(errno)));
  std::ostringstream text;
  text << file.rdbuf();
  if (file.bad()) return fileError(path, "", fmt::format("cannot open: {}", std::strerror(errno)));
  return parseScene(text.str(), path, options);
}

} // namespace sl
