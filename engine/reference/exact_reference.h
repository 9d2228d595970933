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

// The exact reference's shadow rays for a CPU reference that shades points of the tessellated
// meshes the GPU draws (the raster reference). Such a point lies on a chord of its object's
// analytic surface, inside it by up to the tessellation's sag, so it is first moved to the
// nearest point of that surface (nearest_surface.h): a sphere does not shadow its own lit side,
// a torus still shadows its inner ring.
class MeshShadowRays {
public:
  virtual ~MeshShadowRays() = default;
  // The shadow test for points of object `object` (ShadingFrame::shadow).
  virtual const ShadowOracle &forObject(std::uint32_t object) const = 0;
  // Whether the GPU's shadow maps may disagree with the rays at point p of object `object`,
  // shaded with normal n: within the reach of a shadowed light's lookup (bias, normal offset,
  // PCF kernel; exact_reference.cpp gpuReachTexels) of a shadow edge, or where the mesh faces the
  // light and the surface does not (the terminator).
  virtual bool inBand(std::uint32_t object, glm::dvec3 p, glm::dvec3 n) const = 0;
};
// Null when no light casts shadows or an object is a mesh from a file (no analytic surface to
// cast against); textures do not matter.
std::unique_ptr<MeshShadowRays> makeMeshShadowRays(const Scene &scene);

// Whether the exact reference can render `scene`: analytic primitives only (no meshes from files),
// untextured materials, and no image environment. The error names what it cannot render.
Result<void> exactReferenceSupports(const Scene &scene);

} // namespace sl
