#pragma once
// The exact reference: the image the lighting model says a scene should have, computed in double
// precision with exact geometry. Rays are cast against the analytic surfaces of the procedural
// primitives (sphere, icosphere as its sphere, plane, cube, cylinder, cone, torus) under their
// transforms (non-uniform scale and mirroring included), with exact normals, and the model is
// evaluated by sl::shadingd::shadeLights — the same header the shaders compile, in double. The
// camera is the GPU's: Vulkan clip space, pixel centres at +0.5 (samples of a pixel on an n×n grid
// of sub-pixel centres). Back faces are not visible: a ray only hits the outside of a closed
// primitive, and a plane only from its +y side, as the GPU culls them.
//
// Lights that cast shadows are tested with a shadow ray per shaded point (either face of a
// surface blocks, as the GPU's shadow pass draws both): the exact answer that shadow maps
// approximate.
//
// Output: linear RGBA float; rgb = mean over the pixel's samples (background for misses),
// alpha = the fraction of samples that hit (coverage). With 1 sample per pixel alpha is 0 or 1
// exactly as the GPU's coverage at the pixel centre would be with exact geometry.
#include <cstdint>
#include <memory>
#include <vector>

#include "core/result.h"
#include "core/float_image.h"
#include "scene/scene.h"
#include "shading/lighting.h"

namespace sl {

struct ExactReferenceOptions {
  std::uint32_t width = 0; // 0: the scene's output size
  std::uint32_t height = 0;
  std::uint32_t samplesPerAxis = 1; // n: n×n samples per pixel
  unsigned threads = 0;             // 0: hardware concurrency
  // > 0: also mark the pixels whose surface point lies within this many shadow-map texels of a
  // shadow edge (ExactReferenceResult::shadowBand), where a shadow map may differ from shadow
  // rays by its resolution and filter.
  double shadowBandTexels = 0.0;
};

struct ExactReferenceResult {
  ImageF image;
  std::vector<std::uint8_t> shadowBand; // per pixel (row-major): 1 = within the band
  double seconds = 0;                   // wall time of the render
};

ExactReferenceResult renderExactReference(const Scene &scene,
                                          const ExactReferenceOptions &options = {});

// The exact reference's shadow rays, for other CPU references (the raster reference): null when
// no light casts shadows or the scene has surfaces the exact reference cannot intersect.
std::unique_ptr<ShadowOracle> makeShadowRays(const Scene &scene);

// Whether the exact reference can render `scene`: analytic primitives only (no meshes from files),
// untextured materials, and no image environment. The error names what it cannot render.
Result<void> exactReferenceSupports(const Scene &scene);

} // namespace sl
