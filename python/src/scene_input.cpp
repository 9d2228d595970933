#include "scene_input.h"

#include <fmt/format.h>

#include "io/gltf_scene.h"
#include "io/scene_loader.h"
#include "io/scene_overrides.h"

namespace sl::py {

namespace pyb = pybind11;

namespace {

// json.dumps that takes numpy arrays and scalars (anything with tolist()).
std::string jsonText(const pyb::handle &value) {
  const pyb::cpp_function plain([](const pyb::handle &o) -> pyb::object {
    if (pyb::hasattr(o, "tolist")) return o.attr("tolist")();
    throw pyb::type_error(fmt::format("{} is not a JSON value",
                                      pyb::str(pyb::type::handle_of(o)).cast<std::string>()));
  });
  return pyb::module_::import("json")
      .attr("dumps")(value, pyb::arg("default") = plain, pyb::arg("allow_nan") = false)
      .cast<std::string>();
}

// A non-negative whole number (not a bool, which Python counts as one) in [lo, hi].
std::uint32_t wholeNumber(const pyb::handle &value, const char *what, std::uint32_t lo,
                          std::uint32_t hi) {
  if (!pyb::isinstance<pyb::int_>(value) || pyb::isinstance<pyb::bool_>(value))
    throw pyb::type_error(fmt::format("{}: expected an int", what));
  const long long v = value.cast<long long>();
  if (v < lo || v > hi)
    throw pyb::value_error(fmt::format("{}: must be in {}..{}, got {}", what, lo, hi, v));
  return std::uint32_t(v);
}

std::optional<glm::uvec2> sizeSetting(const pyb::handle &size) {
  if (size.is_none()) return std::nullopt;
  if (!pyb::isinstance<pyb::sequence>(size) || pyb::isinstance<pyb::str>(size) ||
      pyb::len(size) != 2)
    throw pyb::type_error("size: expected (width, height)");
  const pyb::sequence pair = pyb::reinterpret_borrow<pyb::sequence>(size);
  return glm::uvec2(wholeNumber(pair[0], "size: width", 1, kMaxImageExtent),
                    wholeNumber(pair[1], "size: height", 1, kMaxImageExtent));
}

std::string deviceSetting(const pyb::handle &device) {
  if (device.is_none()) return "";
  if (pyb::isinstance<pyb::int_>(device)) return std::to_string(device.cast<long long>());
  if (pyb::isinstance<pyb::str>(device)) return device.cast<std::string>();
  throw pyb::type_error("device: expected an index or part of a device name");
}

} // namespace

SceneInput sceneInput(const pyb::handle &scene) {
  if (pyb::isinstance<pyb::dict>(scene)) return {kDictSceneName, jsonText(scene)};
  if (pyb::isinstance<pyb::str>(scene) || pyb::hasattr(scene, "__fspath__"))
    return {pyb::module_::import("os").attr("fspath")(scene).cast<std::string>(), std::nullopt};
  throw pyb::type_error("scene: expected a path (str, os.PathLike) or a dict");
}

std::vector<std::string> overrideTexts(const pyb::handle &overrides) {
  std::vector<std::string> texts;
  if (overrides.is_none()) return texts;
  if (!pyb::isinstance<pyb::dict>(overrides))
    throw pyb::type_error("overrides: expected a dict of PATH: value");
  for (const auto &[path, value] : pyb::reinterpret_borrow<pyb::dict>(overrides)) {
    if (!pyb::isinstance<pyb::str>(path)) throw pyb::type_error("overrides: keys are paths (str)");
    texts.push_back(path.cast<std::string>() + "=" + jsonText(value));
    if (Result<SceneOverride> parsed = parseOverride(texts.back()); !parsed) raise(parsed.error());
  }
  return texts;
}

std::optional<ShadingMethod> shadingSetting(const pyb::handle &shading) {
  if (shading.is_none()) return std::nullopt;
  if (!pyb::isinstance<pyb::str>(shading)) throw pyb::type_error("shading: expected a str");
  const std::string name = shading.cast<std::string>();
  if (const std::optional<ShadingMethod> m = parseShadingMethod(name)) return m;
  throw pyb::value_error(fmt::format("shading: unknown method '{}' (flat, gouraud, phong)", name));
}

RenderSettings renderSettings(const pyb::handle &shading, const pyb::handle &size,
                              const pyb::handle &samples, const pyb::handle &camera,
                              const pyb::handle &device, const pyb::handle &overrides,
                              const pyb::handle &validation) {
  RenderSettings s;
  s.shading = shadingSetting(shading);
  s.size = sizeSetting(size);
  if (!samples.is_none()) s.samples = wholeNumber(samples, "samples", 1, 64);
  if (!camera.is_none()) s.camera = wholeNumber(camera, "camera", 0, 1u << 20);
  s.context.device = deviceSetting(device);
  s.context.validation = !validation.is_none() && validation.cast<bool>();
  s.overrides = overrideTexts(overrides);
  return s;
}

Result<Scene> loadInput(const SceneInput &input, const RenderSettings &settings,
                        const std::vector<std::string> &overrides) {
  const LoadOptions options{.overrides = overrides};
  Result<Scene> scene = input.text ? parseScene(*input.text, input.name, options)
                                   : loadSceneOrModel(input.name, settings.camera, options);
  if (!scene) return scene;
  if (settings.size) {
    scene->output.width = settings.size->x;
    scene->output.height = settings.size->y;
  }
  if (settings.samples) scene->output.samples = settings.samples;
  return scene;
}

void raise(const Error &error) { throw pyb::value_error(error.message); }

} // namespace sl::py
