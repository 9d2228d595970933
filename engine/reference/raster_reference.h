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
#include <vector>

#include "core/float_image.h"
#include "scene/scene.h"

namespace sl {

struct RasterReferenceOptions {
  std::optional<ShadingMethod> shading; // overrides every object's method when set
  std::uint32_t width = 0;              // 0: the scene's output size
  std::uint32_t height = 0;
  unsigned threads = 0; // 0: hardware concurrency
  // Also mark where the GPU's shadow maps may disagree with the reference's shadow rays
  // (RasterReferenceResult::shadowBand), at the places each pipeline evaluates the model:
  // Phong per pixel, Gouraud per vertex and flat per face (a triangle is marked where any of its
  // vertices is).
  bool shadowBand = false;
};

struct RasterReferenceResult {
  ImageF image;
  std::vector<std::uint8_t> shadowBand; // per pixel, row-major, when asked for: 1 = in the band
  // False where lights cast shadows but the scene holds meshes from files, which the shadow rays
  // cannot intersect: the image is then drawn without shadows.
  bool shadowsTraced = true;
};

RasterReferenceResult rasterReference(const Scene &scene,
                                      const RasterReferenceOptions &options = {});
// The image alone.
ImageF renderRasterReference(const Scene &scene, const RasterReferenceOptions &options = {});

} // namespace sl
