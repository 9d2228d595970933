#include "batch/job_scene.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "batch/job_messages.h"
#include "io/gltf_scene.h"
#include "io/scene_loader.h"
#include "io/scene_overrides.h"

namespace sl {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

Json vec3Json(const glm::vec3 &v) { return Json::array({v.x, v.y, v.z}); }

// For checking an interpolated camera with the loader. A float converts to double exactly and
// nlohmann prints the shortest text that reads back as that double, so the values are exact.
Json cameraJson(const Camera &c) {
  return Json{
      {"position", vec3Json(c.position)}, {"target", vec3Json(c.target)}, {"up", vec3Json(c.up)},
      {"fov_y", c.fovYDegrees},           {"near", c.nearPlane},          {"far", c.farPlane}};
}

// The fields of the JSON object text `fields` replace those of `object` (made an object if it is
// not one yet).
void replaceFields(Json &object, const std::string &fields) {
  if (!object.is_object()) object = Json::object();
  const Json replacement = Json::parse(fields); // named: items() of a temporary would dangle
  for (const auto &[key, value] : replacement.items()) object[key] = value;
}

// The scene file's JSON with the job's overrides applied, in the scene file's schema. The
// overrides are applied to the text the loader reads, not to the loaded Scene, so every field the
// scene format has (today's and tomorrow's) is overridden the same way and checked by the loader.
Result<Json> overriddenSceneJson(const BatchJob &job, const fs::path &file) {
  std::ifstream in(job.scene, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  Json scene;
  try {
    scene = Json::parse(text.str(), nullptr, /*allow_exceptions=*/true, /*ignore_comments=*/true);
  } catch (const std::exception &e) { // it loaded a moment ago: the file changed since
    return Error{fmt::format("{}: cannot read again: {}", job.scene.string(), e.what())};
  }
  if (!job.cameraOverride.empty()) replaceFields(scene["camera"], job.cameraOverride);
  if (!job.lightsOverride.empty()) scene["lights"] = Json::parse(job.lightsOverride);
  if (!job.materialsOverride.empty()) {
    Json &materials = scene["materials"];
    if (!materials.is_object()) materials = Json::object();
    const Json overrides = Json::parse(job.materialsOverride);
    for (const auto &[name, fields] : overrides.items()) {
      // "default" may be overridden when the file defines none: the built-in default changes.
      if (!materials.contains(name) && name != "default") {
        std::vector<std::string_view> names{"default"};
        for (const auto &[n, m] : materials.items()) names.push_back(n);
        return fileError(file, fmt::format("{}.materials.{}", job.fieldPath, name),
                         fmt::format("{} has no material '{}'{}", job.scene.string(), name,
                                     spellingHint(name, names)));
      }
      replaceFields(materials[name], fields.dump());
    }
  }
  return scene;
}

// One camera per frame of a camera path; each key, and each interpolated camera, must be a valid
// camera. `base` is the job's camera as JSON (the scene's, with the job's camera override).
Result<std::vector<Camera>> pathCameras(const Json &base, const BatchJob &job,
                                        const fs::path &file) {
  std::vector<Camera> keys;
  for (std::size_t k = 0; k < job.cameraPath.size(); ++k) {
    Json camera = base;
    replaceFields(camera, job.cameraPath[k].json);
    const FieldOrigin origin{"camera", fmt::format("{}.camera_path[{}]", job.fieldPath, k)};
    Result<Scene> key = parseSceneFragment(Json{{"camera", camera}}.dump(), file, {&origin, 1});
    if (!key) return key.error();
    keys.push_back(key->camera);
  }
  std::vector<Camera> cameras;
  const FieldOrigin origin{"camera", job.fieldPath + ".camera_path"};
  for (std::uint32_t f = 0; f < job.frames; ++f) {
    cameras.push_back(cameraPathCamera(keys, job.frames, f));
    Result<Scene> checked =
        parseSceneFragment(Json{{"camera", cameraJson(cameras.back())}}.dump(), file, {&origin, 1});
    if (!checked)
      return Error{fmt::format("{} (the camera interpolated for frame {} of {})",
                               checked.error().message, f, job.frames)};
  }
  return cameras;
}

// The job's output fields (size, samples, exposure, tonemap) as scene fields, so that -D
// output.width and the others, applied after them, win.
void foldSizeAndSamples(Json &scene, const BatchJob &job) {
  if (!job.size && !job.samples && !job.exposure && !job.tonemap) return;
  Json &output = scene["output"];
  if (!output.is_object()) output = Json::object(); // the loader reported any other value
  if (job.size) output["width"] = job.size->x, output["height"] = job.size->y;
  if (job.samples) output["samples"] = *job.samples;
  if (job.exposure) output["exposure"] = *job.exposure;
  if (job.tonemap) output["tonemap"] = toString(*job.tonemap);
}

// The scene file's JSON with the job's overrides and then the command line's -D applied.
Result<Json> sceneJsonFor(const JobFile &file, const BatchJob &job,
                          std::span<const SceneOverride> defines) {
  Result<Json> patched = overriddenSceneJson(job, file.path);
  if (!patched || defines.empty()) return patched;
  foldSizeAndSamples(*patched, job);
  if (Result<void> ok = applyOverrides(*patched, defines, job.scene); !ok) return ok.error();
  return patched;
}

} // namespace

Camera turntableCamera(const Camera &base, const Turntable &t, std::uint32_t frame) {
  if (frame == 0) return base;
  const double angle = glm::radians(double(t.degrees) * frame / t.frames);
  const glm::dvec3 k = glm::normalize(glm::dvec3(t.axis));
  // Rodrigues: v·cosθ + (k×v)·sinθ + k(k·v)(1 − cosθ).
  auto rotate = [&](const glm::dvec3 &v) {
    return v * std::cos(angle) + glm::cross(k, v) * std::sin(angle) +
           k * glm::dot(k, v) * (1.0 - std::cos(angle));
  };
  Camera c = base;
  const glm::dvec3 target(base.target);
  c.position = glm::vec3(target + rotate(glm::dvec3(base.position) - target));
  c.up = glm::vec3(rotate(glm::dvec3(base.up)));
  return c;
}

Camera cameraPathCamera(const std::vector<Camera> &keys, std::uint32_t frames,
                        std::uint32_t frame) {
  if (keys.size() == 1 || frames <= 1) return keys.front();
  const double at = double(frame) * double(keys.size() - 1) / double(frames - 1);
  const std::size_t k = std::min(std::size_t(at), keys.size() - 2);
  const float t = float(at - double(k));
  if (t == 0.0f) return keys[k];
  if (t == 1.0f) return keys[k + 1];
  const Camera &a = keys[k], &b = keys[k + 1];
  auto mix = [t](auto x, auto y) { return x + (y - x) * t; };
  return Camera{.position = mix(a.position, b.position),
                .target = mix(a.target, b.target),
                .up = mix(a.up, b.up),
                .fovYDegrees = mix(a.fovYDegrees, b.fovYDegrees),
                .nearPlane = mix(a.nearPlane, b.nearPlane),
                .farPlane = mix(a.farPlane, b.farPlane)};
}

Result<JobScene> prepareJobScene(const JobFile &file, const BatchJob &job,
                                 const LoadOptions &load) {
  Result<std::vector<SceneOverride>> defines = parseOverrides(load.overrides);
  if (!defines) return defines.error();
  LoadOptions plain = load; // -D applies after the job's overrides, below
  plain.overrides.clear();
  // The scene's own problems first, reported as `shadelab render` would report them. A glTF
  // model becomes a scene with a framing camera and, without lights, the default rig.
  Result<Scene> loaded = loadSceneOrModel(job.scene, std::nullopt, plain);
  if (!loaded) return loaded.error();
  JobScene js{std::move(*loaded), {}};
  const bool overrides =
      !job.cameraOverride.empty() || !job.lightsOverride.empty() || !job.materialsOverride.empty();
  if (isGltfPath(job.scene) && (overrides || !job.cameraPath.empty()))
    return fileError(file.path, job.fieldPath + ".scene",
                     fmt::format("camera, light and material overrides and camera paths need a "
                                 "scene file; {} is a glTF model (place it in a scene with "
                                 "\"mesh\": {{\"type\": \"gltf\", \"path\": ...}})",
                                 job.scene.string()));
  if (isGltfPath(job.scene) && !defines->empty()) return overridesNeedASceneFile(job.scene);
  const bool reparse = overrides || !defines->empty();
  Json sceneJson;
  if (reparse || !job.cameraPath.empty()) {
    Result<Json> patched = sceneJsonFor(file, job, *defines);
    if (!patched) return patched.error();
    sceneJson = std::move(*patched);
  }
  if (reparse) {
    const FieldOrigin origins[] = {{"camera", job.fieldPath + ".camera"},
                                   {"lights", job.fieldPath + ".lights"},
                                   {"materials", job.fieldPath + ".materials"}};
    Result<Scene> scene =
        parseSceneFragment(sceneJson.dump(), file.path, origins, plain, {*defines, job.scene});
    if (!scene) return scene.error();
    js.scene = std::move(*scene);
    js.scene.source = job.scene;
  }
  Scene &scene = js.scene;
  if (job.size && defines->empty()) { // with -D, folded into the JSON above
    scene.output.width = job.size->x;
    scene.output.height = job.size->y;
  }
  if (job.samples && defines->empty()) scene.output.samples = *job.samples;
  if (job.exposure && defines->empty()) scene.output.exposure = *job.exposure;
  if (job.tonemap && defines->empty()) scene.output.tonemap = *job.tonemap;
  if (!job.cameraPath.empty()) {
    Result<std::vector<Camera>> cameras =
        pathCameras(sceneJson.value("camera", Json::object()), job, file.path);
    if (!cameras) return cameras.error();
    js.cameras = std::move(*cameras);
  } else {
    for (std::uint32_t f = 0; f < job.frames; ++f)
      js.cameras.push_back(job.turntable ? turntableCamera(scene.camera, *job.turntable, f)
                                         : scene.camera);
  }
  return js;
}

} // namespace sl
