#include "reports.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "check/check_report.h"
#include "check/checker.h"
#include "image/compare_report.h"
#include "images.h"
#include "reference/exact_reference.h"

namespace sl::py {

namespace pyb = pybind11;

pyb::object pythonValue(const std::string &json) {
  return pyb::module_::import("json").attr("loads")(json);
}

pyb::array_t<float> reference(const pyb::handle &scene, unsigned spp, const pyb::handle &size,
                              const pyb::handle &overrides, unsigned threads) {
  const unsigned perAxis = unsigned(std::lround(std::sqrt(double(spp))));
  if (spp < 1 || perAxis * perAxis != spp)
    throw pyb::value_error(fmt::format("spp: {} is not a perfect square (1, 4, 9, 16, ...)", spp));
  const SceneInput input = sceneInput(scene);
  const pyb::none none;
  const RenderSettings settings = renderSettings(none, size, none, none, none, overrides, none);
  Scene loaded = orRaise(loadInput(input, settings, settings.overrides));
  orRaise(exactReferenceSupports(loaded));
  ExactReferenceResult result;
  {
    pyb::gil_scoped_release unlocked;
    result = renderExactReference(loaded, {.samplesPerAxis = perAxis, .threads = threads});
  }
  return toArray(std::move(result.image));
}

pyb::object compare(const pyb::handle &a, const pyb::handle &b, const std::string &mask,
                    double peak, const pyb::handle &maxError) {
  ImageFile fileA = imageArgument(a, "a"), fileB = imageArgument(b, "b");
  CompareReport report = orRaise(compareImageFiles(fileA, fileB, mask, peak));
  auto name = [](const pyb::handle &image) -> std::optional<std::string> {
    if (pyb::isinstance<pyb::str>(image) || pyb::hasattr(image, "__fspath__"))
      return pyb::module_::import("os").attr("fspath")(image).cast<std::string>();
    return std::nullopt;
  };
  report.a = name(a);
  report.b = name(b);
  if (!maxError.is_none()) applyMaxError(report, maxError.cast<double>());
  return pythonValue(compareJson(report).dump());
}

pyb::object check(const pyb::handle &scene, const pyb::handle &shading,
                  const pyb::handle &tolerance, const pyb::handle &device,
                  const pyb::handle &overrides, const pyb::handle &validation) {
  const SceneInput input = sceneInput(scene);
  const pyb::none none;
  const RenderSettings settings =
      renderSettings(none, none, none, none, device, overrides, validation);
  const Scene loaded = orRaise(loadInput(input, settings, settings.overrides));
  const std::optional<ShadingMethod> only = shadingSetting(shading);
  std::optional<float> tol;
  if (!tolerance.is_none()) tol = tolerance.cast<float>();
  const HardCase *hardCase = input.text ? nullptr : findHardCase(input.name);
  const CheckOptions options = checkOptionsFor(hardCase, loaded, only, tol);
  GpuSession session;
  CheckResult result;
  Result<void> started;
  std::uint32_t messages = 0;
  {
    pyb::gil_scoped_release unlocked;
    started = startSession(session, settings.context);
    if (started) result = checkScene(session, loaded, options);
    endSession(session);
    messages = validationMessages(session);
  }
  if (!started) throw std::runtime_error(started.error().message);
  if (messages)
    throw std::runtime_error(fmt::format("{} Vulkan validation messages (see stderr)", messages));
  return pythonValue(sceneCheckJson(input.name, result, options, hardCase).dump());
}

} // namespace sl::py
