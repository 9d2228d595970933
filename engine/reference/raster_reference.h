#pragma once
// The CPU reference of the GPU pipelines: the same meshes, matrices and reflection model
// (shading/lighting.h, the very header the shaders include), evaluated at the same places —
// flat: once per triangle at its centroid with its face normal; Gouraud: at the vertices, colours
// interpolated perspective-correctly; Phong: world position and normal interpolated
// perspective-correctly at each pixel centre, normal renormalised. It rasterises like Vulkan:
// pixel centres at +0.5, Vulkan clip space (y down, depth 0..1, near-plane clipping), depth test
// LESS, back faces culled (winding flipped for mirrored objects). The result is linear RGBA float
// with alpha = 1 where an object covers the pixel centre and 0 on the background.
//
// It is a test oracle, not an exact image: the exact, analytic-geometry reference is a separate
// renderer. Runs on all cores (rows are split between threads).
#include <cstdint>
#include <optional>

#include "core/float_image.h"
#include "scene/scene.h"

namespace sl {

struct RasterReferenceOptions {
  std::optional<ShadingMethod> shading; // overrides every object's method when set
  std::uint32_t width = 0;              // 0: the scene's output size
  std::uint32_t height = 0;
  unsigned threads = 0; // 0: hardware concurrency
};

ImageF renderRasterReference(const Scene &scene, const RasterReferenceOptions &options = {});

} // namespace sl
