#pragma once
// What the module's functions take, read from their Python arguments: the scene (a path to a
// scene file or glTF model, or a dict in the scene file's format), the -D overrides as a dict, and
// the options render and Renderer share. Scenes are read by the engine's loader either way, so a
// dict is checked exactly as a file is, with the same one-line messages; a bad value raises
// ValueError with the message the CLI prints after "shadelab: error: ".
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <pybind11/pybind11.h>

#include "core/result.h"
#include "gpu/context.h"
#include "scene/scene.h"

namespace sl::py {

// How a dict scene is named in messages ("<dict>: lights[0].attenuation: ..."); its relative
// paths (textures, glTF files) are relative to the working directory.
inline constexpr const char *kDictSceneName = "<dict>";

struct SceneInput {
  std::string name;                // the path as given, or kDictSceneName
  std::optional<std::string> text; // a dict's JSON text
};

// A str or os.PathLike path, or a dict (json.dumps; numpy values through tolist()); TypeError
// for anything else.
SceneInput sceneInput(const pybind11::handle &scene);

// {"lights[0].diffuse": [1, 0, 0]} -> {"lights[0].diffuse=[1, 0, 0]"}, in the dict's order, each
// checked as -D checks it (io/scene_overrides.h). None -> nothing.
std::vector<std::string> overrideTexts(const pybind11::handle &overrides);

// The options of render and Renderer, checked.
struct RenderSettings {
  std::optional<ShadingMethod> shading; // every object's method
  std::optional<glm::uvec2> size;       // the output's, else the scene's
  std::uint32_t samples = 0;            // MSAA samples; 0: the scene's output.samples
  std::optional<std::uint32_t> camera;  // glTF models: the file's camera N
  ContextOptions context;               // device and validation
  std::vector<std::string> overrides;   // -D texts
};
RenderSettings renderSettings(const pybind11::handle &shading, const pybind11::handle &size,
                              const pybind11::handle &samples, const pybind11::handle &camera,
                              const pybind11::handle &device, const pybind11::handle &overrides,
                              const pybind11::handle &validation);
std::optional<ShadingMethod> shadingSetting(const pybind11::handle &shading);

// The scene with `overrides` applied (a scene file or dict; a glTF model takes none), then the
// settings' size and samples: as `render` prepares it.
Result<Scene> loadInput(const SceneInput &input, const RenderSettings &settings,
                        const std::vector<std::string> &overrides);

// Raises ValueError with the error's message.
[[noreturn]] void raise(const Error &error);
template <class T> T orRaise(Result<T> result) {
  if (!result) raise(result.error());
  return std::move(*result);
}
inline void orRaise(const Result<void> &result) {
  if (!result) raise(result.error());
}

} // namespace sl::py
