#pragma once
// shadelab.Renderer: a GPU session (render/gpu_session.h) that keeps the device, the pipelines and
// the uploaded scene between frames, as `render --frames N` and the viewer do. A frame with -D
// overrides reads the scene again and reuses the upload where render/scene_reuse.h allows (a
// camera or light changed: no upload), so that a sweep costs frames, not start-ups.
// shadelab.render is one frame of a Renderer made for it, so it equals `shadelab render`'s EXR.
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "render/gpu_session.h"
#include "render/render_frame.h"
#include "render/scene_reuse.h"
#include "scene_input.h"

namespace sl::py {

struct Session {
  SceneInput input;
  RenderSettings settings;
  Scene scene; // loaded with settings.overrides: what a frame without more overrides draws
  GpuSession gpu;
  SharedUpload upload;
  FrameTiming timing; // the last frame's
  double callMs = 0;  // the last render call's wall time: load, upload, frame, readback
  std::uint32_t validationBefore = 0;
  bool closed = false;
  std::mutex mutex; // one frame at a time: render releases the GIL
};

// Loads the scene and starts the session (ValueError for the scene or settings, RuntimeError
// for the device). The caller holds the GIL; it is released while the device starts.
void openSession(Session &s, SceneInput input, RenderSettings settings);

// One frame: the scene with `overrides` (-D texts) applied on top of the session's, or the
// session's when there are none; `shading` overrides the session's. The GIL is released while
// it loads, renders and reads back. RuntimeError when the validation layer reported messages.
ImageF renderSession(Session &s, const std::vector<std::string> &overrides,
                     std::optional<ShadingMethod> shading);

// Tears the session down (idempotent); RuntimeError when validation reported messages at
// teardown (leaked objects).
void closeSession(Session &s);

// The last frame's timings: gpu_ms (timestamps), cpu_ms (record, submit, wait), call_ms (the
// whole call) and the pipeline statistics where the device has them.
pybind11::dict timingsOf(const Session &s);

} // namespace sl::py
