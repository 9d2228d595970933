// The `shadelab` Python module's bindings (docs/python.md): each function reads its arguments
// (scene_input.h) and calls what the CLI's command calls. The docstrings are the reference.
#include <filesystem>
#include <memory>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "images.h"
#include "io/scene_writer.h"
#include "reports.h"
#include "session.h"

namespace sl::py {

namespace pyb = pybind11;
using namespace pybind11::literals;

namespace {

std::unique_ptr<Session> newSession(const pyb::handle &scene, const pyb::handle &shading,
                                    const pyb::handle &size, const pyb::handle &samples,
                                    const pyb::handle &camera, const pyb::handle &device,
                                    const pyb::handle &overrides, const pyb::handle &validation) {
  auto s = std::make_unique<Session>();
  SceneInput input = sceneInput(scene);
  openSession(*s, std::move(input),
              renderSettings(shading, size, samples, camera, device, overrides, validation));
  return s;
}

pyb::array_t<float> renderOnce(const pyb::handle &scene, const pyb::handle &shading,
                               const pyb::handle &size, const pyb::handle &samples,
                               const pyb::handle &camera, const pyb::handle &device,
                               const pyb::handle &overrides, const pyb::handle &validation) {
  std::unique_ptr<Session> s =
      newSession(scene, shading, size, samples, camera, device, overrides, validation);
  ImageF image = renderSession(*s, {}, std::nullopt);
  closeSession(*s);
  return toArray(std::move(image));
}

// The scene as a dict in the scene file's format (io/scene_writer.h), paths relative to the
// working directory, as a dict scene's are read.
pyb::object loadScene(const pyb::handle &scene, const pyb::handle &overrides,
                      const pyb::handle &camera) {
  const pyb::none none;
  const RenderSettings settings = renderSettings(none, none, none, camera, none, overrides, none);
  const Scene loaded = orRaise(loadInput(sceneInput(scene), settings, settings.overrides));
  const std::string text =
      orRaise(sceneToJson(loaded, std::filesystem::current_path() / kDictSceneName));
  return pythonValue(text);
}

const char *kRenderDoc = R"(Renders a scene as `shadelab render SCENE -o OUT.exr` does.

scene: a path to a scene file (.json) or glTF model (.gltf, .glb), or a dict in the scene
  file's format (docs/scene-format.md).
shading: 'flat', 'gouraud' or 'phong' for every object (default: each object's own).
size: (width, height) in place of the scene's output size.
samples: MSAA samples per pixel in place of output.samples.
camera: glTF models: the file's camera N instead of a camera framing the model.
device: index or part of the name of the Vulkan device (default: SHADELAB_DEVICE, else the best).
overrides: {PATH: value} as -D PATH=VALUE, e.g. {'lights[1].diffuse': [1, 0, 0]}.
validation: enable VK_LAYER_KHRONOS_validation; any message raises RuntimeError.

Returns a float32 array of shape (height, width, 4): linear RGB as computed, unclamped, alpha =
coverage; bit for bit the EXR the CLI writes. A bad scene or argument raises ValueError with the
CLI's one-line message.)";

} // namespace

void defineRenderer(pyb::module_ &m) {
  pyb::class_<Session>(m, "Renderer", R"(A GPU session that keeps the device, the pipelines and the
uploaded scene between frames. Takes render()'s arguments. render(overrides=...) changes the
scene for one frame; a change to the camera or lights reuses the upload (timings['scene_uploads']
counts uploads). Use as a context manager, or call close(), to free the device at once.)")
      .def(pyb::init(&newSession), "scene"_a, "shading"_a = pyb::none(), "size"_a = pyb::none(),
           "samples"_a = pyb::none(), "camera"_a = pyb::none(), "device"_a = pyb::none(),
           "overrides"_a = pyb::none(), "validation"_a = pyb::none())
      .def(
          "render",
          [](Session &s, const pyb::handle &overrides, const pyb::handle &shading) {
            const std::vector<std::string> texts = overrideTexts(overrides);
            return toArray(renderSession(s, texts, shadingSetting(shading)));
          },
          "overrides"_a = pyb::none(), "shading"_a = pyb::none(),
          "One frame, as shadelab.render returns it; overrides ({PATH: value}) apply on top of the "
          "Renderer's for this frame only; shading overrides the Renderer's.")
      .def_property_readonly("timings", &timingsOf,
                             "The last frame: gpu_ms (timestamp queries), cpu_ms (record, submit, "
                             "wait), call_ms (the whole render call), pipeline statistics where "
                             "the device has them, scene_uploads and scene_reuses.")
      .def_property_readonly(
          "device", [](const Session &s) { return s.gpu.context.chosen.name; },
          "The Vulkan device's name.")
      .def_property_readonly(
          "validation_messages", [](const Session &s) { return validationMessages(s.gpu); },
          "Messages the validation layer has reported (0 without validation).")
      .def("close", &closeSession, "Frees the device now (idempotent).")
      .def("__enter__", [](Session &s) -> Session & { return s; })
      .def("__exit__", [](Session &s, const pyb::args &) { closeSession(s); });
}

PYBIND11_MODULE(_shadelab, m) {
  m.doc() = "shadelab: renders, references and image metrics as numpy arrays (docs/python.md)";
  m.def("render", &renderOnce, kRenderDoc, "scene"_a, "shading"_a = pyb::none(),
        "size"_a = pyb::none(), "samples"_a = pyb::none(), "camera"_a = pyb::none(),
        "device"_a = pyb::none(), "overrides"_a = pyb::none(), "validation"_a = pyb::none());
  defineRenderer(m);
  m.def("load_scene", &loadScene, "scene"_a, "overrides"_a = pyb::none(), "camera"_a = pyb::none(),
        "Reads a scene file, glTF model or dict as render does (ValueError with the CLI's "
        "message) and returns it as a dict in the scene file's format.");
  m.def(
      "reference", &reference, "scene"_a, "spp"_a = 1, "size"_a = pyb::none(),
      "overrides"_a = pyb::none(), "threads"_a = 0,
      "The exact CPU reference (`shadelab reference`): spp samples per pixel on a sqrt(spp) grid, "
      "as render's array.");
  m.def("compare", &compare, "a"_a, "b"_a, "mask"_a = "all", "peak"_a = 1.0,
        "max_error"_a = pyb::none(),
        "`shadelab compare --json` of two images (arrays (H, W, 4) or (H, W, 3), or paths) as a "
        "dict with its keys; mask: all, both, a or b.");
  m.def("check", &check, "scene"_a, "shading"_a = pyb::none(), "tolerance"_a = pyb::none(),
        "device"_a = pyb::none(), "overrides"_a = pyb::none(), "validation"_a = pyb::none(),
        "`shadelab check --json`'s object for one scene: {scene, passed, methods: [one per "
        "pipeline]}.");
  m.def(
      "read_image",
      [](const pyb::handle &path) {
        if (!pyb::isinstance<pyb::str>(path) && !pyb::hasattr(path, "__fspath__"))
          throw pyb::type_error("path: expected a str or os.PathLike");
        return toArray(std::move(imageArgument(path, "path").image));
      },
      "path"_a, "An image file as a float32 (H, W, 4) array, read as `compare` reads it.");
}

} // namespace sl::py
