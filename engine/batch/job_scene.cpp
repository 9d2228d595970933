#include "batch/job_scene.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "batch/job_messages.h"
#include "scene/scene_loader.h"

namespace sl {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

Json vec3Json(const glm::vec3 &v) { return Json::array({v.x, v.y, v.z}); }

// A float converts to double exactly and nlohmann prints the shortest text that reads back as
// that double, so cameras and materials survive the round trip through the loader bit for bit.
Json cameraJson(const Camera &c) {
  return Json{{"position", vec3Json(c.position)}, {"target", vec3Json(c.target)},
              {"up", vec3Json(c.up)},             {"fov_y", c.fovYDegrees},
              {"near", c.nearPlane},              {"far", c.farPlane}};
}

Json materialJson(const Material &m) {
  return Json{{"ambient", vec3Json(m.ambient)},
              {"diffuse", vec3Json(m.diffuse)},
              {"specular", vec3Json(m.specular)},
              {"shininess", m.shininess},
              {"specular_model", m.specularModel == SpecularModel::Blinn ? "blinn" : "phong"}};
}

// `base` with the fields of the JSON object `fields` replaced.
Json merged(Json base, const std::string &fields) {
  const Json replacement = Json::parse(fields); // named: items() of a temporary would dangle
  for (const auto &[key, value] : replacement.items()) base[key] = value;
  return base;
}

Result<Camera> readCamera(const Json &camera, const fs::path &file, std::string_view path) {
  Result<Scene> s = parseSceneFragment(Json{{"camera", camera}}.dump(), "camera", file, path);
  if (!s) return s.error();
  return s->camera;
}

Result<void> applyMaterials(Scene &scene, const BatchJob &job, const fs::path &file) {
  const std::string path = job.fieldPath + ".materials";
  const Json overrides = Json::parse(job.materialsOverride);
  for (const auto &[name, fields] : overrides.items()) {
    auto it = std::find_if(scene.materials.begin(), scene.materials.end(),
                           [&](const Material &m) { return m.name == name; });
    if (it == scene.materials.end()) {
      std::vector<std::string_view> names;
      for (const Material &m : scene.materials) names.push_back(m.name);
      return fileError(file, fmt::format("{}.{}", path, name),
                       fmt::format("{} has no material '{}'{}", job.scene.string(), name,
                                   spellingHint(name, names)));
    }
    const Json fragment{{"materials", {{name, merged(materialJson(*it), fields.dump())}}}};
    Result<Scene> s = parseSceneFragment(fragment.dump(), "materials", file, path);
    if (!s) return s.error();
    *it = s->materials.front(); // keeps its name, so objects still refer to it
  }
  return {};
}

// One camera per frame of a camera path; each key, and each interpolated camera, must be a valid
// camera.
Result<std::vector<Camera>> pathCameras(const Camera &base, const BatchJob &job,
                                        const fs::path &file) {
  std::vector<Camera> keys;
  for (std::size_t k = 0; k < job.cameraPath.size(); ++k) {
    Result<Camera> key = readCamera(merged(cameraJson(base), job.cameraPath[k].json), file,
                                    fmt::format("{}.camera_path[{}]", job.fieldPath, k));
    if (!key) return key.error();
    keys.push_back(*key);
  }
  std::vector<Camera> cameras;
  for (std::uint32_t f = 0; f < job.frames; ++f) {
    cameras.push_back(cameraPathCamera(keys, job.frames, f));
    Result<Camera> checked =
        readCamera(cameraJson(cameras.back()), file, job.fieldPath + ".camera_path");
    if (!checked)
      return Error{fmt::format("{} (the camera interpolated for frame {} of {})",
                               checked.error().message, f, job.frames)};
  }
  return cameras;
}

bool isGltf(const fs::path &p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ".gltf" || e == ".glb";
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

Result<JobScene> prepareJobScene(const JobFile &file, const BatchJob &job) {
  if (isGltf(job.scene))
    return fileError(file.path, job.fieldPath + ".scene",
                     fmt::format("glTF import is not available yet: {}", job.scene.string()));
  Result<Scene> loaded = loadSceneFile(job.scene);
  if (!loaded) return loaded.error();
  JobScene js{std::move(*loaded), {}};
  Scene &scene = js.scene;
  if (job.size) {
    scene.output.width = job.size->x;
    scene.output.height = job.size->y;
  }
  if (job.samples) scene.output.samples = *job.samples;
  if (job.lights) scene.lights = *job.lights;
  if (!job.materialsOverride.empty())
    if (Result<void> ok = applyMaterials(scene, job, file.path); !ok) return ok.error();
  if (!job.cameraOverride.empty()) {
    Result<Camera> camera = readCamera(merged(cameraJson(scene.camera), job.cameraOverride),
                                       file.path, job.fieldPath + ".camera");
    if (!camera) return camera.error();
    scene.camera = *camera;
  }
  if (!job.cameraPath.empty()) {
    Result<std::vector<Camera>> cameras = pathCameras(scene.camera, job, file.path);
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
