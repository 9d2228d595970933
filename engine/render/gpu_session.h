#pragma once
// Everything a command holds on the GPU, owned in one place: the context, the renderer, the
// uploaded scene and the offscreen target, created in that order and torn down in reverse order
// by endSession (or the destructor). `render`, `check`, `batch`, `bench`, the viewer, the
// performance programs and the GPU test fixture all hold one. A session does not move once
// started: the renderer keeps a pointer to the context.
#include <cstdint>
#include <vector>

#include <vulkan/vulkan.h>

#include "core/result.h"
#include "gpu/context.h"
#include "gpu/offscreen_target.h"
#include "render/gpu_scene.h"
#include "render/renderer.h"

namespace sl {

struct GpuSession {
  GpuContext context;
  Renderer renderer;
  GpuScene scene;         // empty until useScene
  OffscreenTarget target; // empty until useTarget

  GpuSession() = default;
  GpuSession(const GpuSession &) = delete;
  GpuSession &operator=(const GpuSession &) = delete;
  ~GpuSession();
};

// Creates the context and the renderer. On failure the session holds nothing that needs freeing
// beyond what endSession frees.
Result<void> startSession(GpuSession &s, const ContextOptions &options);

// Whether startSession has succeeded (and endSession not run since).
inline bool sessionStarted(const GpuSession &s) { return s.renderer.context != nullptr; }

// Uploads `scene` (meshes[i] for objects[i] when given, as uploadScene), replacing the scene
// uploaded before; the device is idle afterwards.
void useScene(GpuSession &s, const Scene &scene, const std::vector<Mesh> *meshes = nullptr);

// Makes `target` an offscreen target of this extent, format and sample count, keeping the one
// there when it already is (every frame has completed: renderFrame waits).
void useTarget(GpuSession &s, VkExtent2D extent, ColorFormat format, std::uint32_t samples = 1);

// A new renderer on the same context, for what a second run finds in the caches (the bench's
// pipeline-creation rows, the pipeline-cache test): endRenderer tears down the target, the scene
// and the renderer, which saves its pipeline cache; startRenderer creates the renderer again,
// reading SHADELAB_PIPELINE_CACHE as it is then.
void endRenderer(GpuSession &s);
Result<void> startRenderer(GpuSession &s);

// Target, scene, renderer, context, in that order, after the device is idle; safe to call twice.
// The validation count (context.validation) stays readable afterwards: the layer reports leaked
// objects when the device and instance go, so a test counts after this.
void endSession(GpuSession &s);

// How many messages the validation layer has reported so far (0 without validation).
inline std::uint32_t validationMessages(const GpuSession &s) {
  return s.context.validation->total();
}

} // namespace sl
