#include "render/gpu_session.h"

#include <utility>

namespace sl {

GpuSession::~GpuSession() { endSession(*this); }

Result<void> startSession(GpuSession &s, const ContextOptions &options) {
  Result<GpuContext> context = createContext(options);
  if (!context) return context.error();
  s.context = std::move(*context);
  return startRenderer(s);
}

Result<void> startRenderer(GpuSession &s) {
  Result<Renderer> renderer = createRenderer(s.context);
  if (!renderer) return renderer.error();
  s.renderer = std::move(*renderer);
  return {};
}

void useScene(GpuSession &s, const Scene &scene, const std::vector<Mesh> *meshes) {
  destroyGpuScene(s.renderer, s.scene); // waits for the device first
  s.scene = uploadScene(s.renderer, scene, meshes);
}

void useTarget(GpuSession &s, VkExtent2D extent, ColorFormat format, std::uint32_t samples) {
  OffscreenTarget &t = s.target;
  if (t.color.image && t.extent.width == extent.width && t.extent.height == extent.height &&
      t.format == format && std::uint32_t(t.samples) == samples)
    return;
  destroyOffscreenTarget(s.context, t);
  t = createOffscreenTarget(s.context, extent, format, samples);
}

void endRenderer(GpuSession &s) {
  if (!s.renderer.context) return;
  destroyOffscreenTarget(s.context, s.target);
  destroyGpuScene(s.renderer, s.scene);
  destroyRenderer(s.renderer); // saves the pipeline cache, leaves an empty Renderer
}

void endSession(GpuSession &s) {
  endRenderer(s);
  destroyContext(s.context);
}

} // namespace sl
