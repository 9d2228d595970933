#include "session.h"

#include <chrono>
#include <stdexcept>

#include <fmt/format.h>

#include "io/scene_overrides.h"
#include "render/output_limits.h"

namespace sl::py {

namespace pyb = pybind11;

namespace {

void checkValidation(Session &s) {
  const std::uint32_t now = validationMessages(s.gpu);
  if (now == s.validationBefore) return;
  const std::uint32_t added = now - s.validationBefore;
  s.validationBefore = now;
  throw std::runtime_error(fmt::format("{} Vulkan validation messages (see stderr)", added));
}

// What set output.samples, as the device-limit message names it (render/output_limits.h).
std::string samplesOrigin(const Session &s, const std::vector<std::string> &overrides) {
  if (s.settings.samples) return "samples";
  const std::string define = overrideSetting(overrides, "output.samples");
  return (define.empty() ? "" : define + ": ") + s.input.name + ": output.samples";
}

} // namespace

void openSession(Session &s, SceneInput input, RenderSettings settings) {
  s.input = std::move(input);
  s.settings = std::move(settings);
  s.scene = orRaise(loadInput(s.input, s.settings, s.settings.overrides));
  Result<void> started;
  {
    pyb::gil_scoped_release unlocked;
    started = startSession(s.gpu, s.settings.context);
  }
  if (!started) throw std::runtime_error(started.error().message);
}

ImageF renderSession(Session &s, const std::vector<std::string> &overrides,
                     std::optional<ShadingMethod> shading) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::string> all = s.settings.overrides;
  all.insert(all.end(), overrides.begin(), overrides.end());
  ImageF image;
  Result<void> ok;
  {
    pyb::gil_scoped_release unlocked;
    std::lock_guard lock(s.mutex);
    // Checked under the lock: another thread may have closed the session meanwhile.
    if (s.closed) ok = Error{"the Renderer is closed"};
    Result<Scene> scene =
        overrides.empty() ? Result<Scene>(s.scene) : loadInput(s.input, s.settings, all);
    if (ok && !scene) ok = scene.error();
    if (ok)
      ok = checkOutputLimits(s.gpu.context, scene->output, s.input.name, samplesOrigin(s, all));
    if (ok) {
      const Scene &frame = useSharedScene(s.gpu, s.upload, std::move(*scene));
      useTarget(s.gpu, {frame.output.width, frame.output.height}, ColorFormat::Float32,
                frame.output.samples);
      const FrameOptions options{.shading = shading ? shading : s.settings.shading};
      s.timing = renderFrame(s.gpu.renderer, s.gpu.scene, frame, s.gpu.target, options);
      image = readbackImage(s.gpu.target);
    }
  }
  if (!ok && s.closed) throw std::runtime_error(ok.error().message);
  orRaise(ok);
  s.callMs =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  checkValidation(s);
  return image;
}

void closeSession(Session &s) {
  {
    pyb::gil_scoped_release unlocked;
    std::lock_guard lock(s.mutex);
    if (s.closed) return;
    s.closed = true;
    s.upload = {};
    endSession(s.gpu);
  }
  checkValidation(s);
}

pyb::dict timingsOf(const Session &s) {
  pyb::dict d;
  d["gpu_ms"] = s.timing.gpuMs;
  d["cpu_ms"] = s.timing.cpuMs;
  d["call_ms"] = s.callMs;
  if (const std::optional<PipelineStats> &p = s.timing.statistics) {
    d["vertex_invocations"] = p->vertexInvocations;
    d["fragment_invocations"] = p->fragmentInvocations;
    d["compute_invocations"] = p->computeInvocations;
    d["clipping_primitives"] = p->clippingPrimitives;
  }
  d["scene_uploads"] = s.upload.uploads;
  d["scene_reuses"] = s.upload.reuses;
  return d;
}

} // namespace sl::py
