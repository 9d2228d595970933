#pragma once
// The numerical hard-case checker (docs/robustness.md, ../shared/HARDCASES.md). checkScene renders
// a scene with each requested pipeline into RGBA32F (one sample, blending off) with the background
// cleared to a sentinel, reads it back and checks, per pipeline:
//   - no NaN or Inf anywhere, found by BIT PATTERN ((bits & 0x7f800000) == 0x7f800000), never by
//     comparisons that a fast-math build could fold away;
//   - no negative value in a covered pixel (the sentinel marks uncovered ones, so the background
//     never counts);
//   - nothing above the analytic bound Σ_lights ka·Ia + (kd·Id + ks·Is)·f_max (analyticBound);
//   - agreement with the CPU reference (rasterReference, the same lighting header at the
//     same places) under the case's tolerance, away from coverage edges, the case's masks and
//     the shadow band: where a light's shadow-map lookup (its bias, normal offset and PCF kernel)
//     reaches across a shadow edge, or the mesh faces the light where its analytic surface does
//     not, the map and the reference's shadow rays may disagree (raster_reference.h). Flat and
//     Gouraud evaluate shadows per face and per vertex, so there a whole triangle is masked when
//     one of its points is in the band.
// The error of a pixel is max over r, g, b of max(0, |gpu − ref| − s·Δ) / max(1, |ref|): absolute
// for values up to 1, relative above (HDR scenes), after a shift allowance s·Δ, where Δ is the
// largest difference between the reference pixel and a covered neighbour and s = 1/64 pixel:
// two rasterisers sample a triangle at positions that differ by sub-pixel amounts (vertices snap
// to 1/256 pixel; ~0.0035 pixel measured between lavapipe and the reference), which moves steep
// gradients (a terminator at Id = 1e4) by far more than any tolerance on the value. NaN counts
// as an infinite error.
//
// Per-case settings (tolerance, pipelines, masks, which negative controls a case is for, known
// failures) live in the table of hardCases(), keyed by the scene's file name: the scene loader
// rejects unknown top-level keys, so they cannot live in the scene file itself.
#include <bit>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "core/float_image.h"
#include "render/gpu_session.h"
#include "scene/mesh.h"
#include "scene/scene.h"

namespace sl {

// Uncovered pixels are cleared to this in every channel (alpha 0); no shading result equals it.
inline constexpr float kBackgroundSentinel = -1234.5f;

// The tolerance on the pixel error of untextured scenes. GPU and CPU run the same float formulas
// and differ by FMA contraction, inversesqrt and barycentric rounding: after the shift allowance
// lavapipe is within 5.4e-7 of the reference on every hard case and shipped scene (one pixel on a
// light at the surface aside, which the mismatch fraction absorbs). Vulkan sets no precision for
// interpolation, so this is kept at 1e-5, ~20× that, for devices that round otherwise; the
// comparison adds Vulkan's precision of pow (kPowTolerancePerShininess·α, below).
inline constexpr float kUntexturedTolerance = 1e-5f;
// pow(b, α) = exp2(α·log2 b) with log2 allowed 2^-21 absolute: about 3.3e-7·α relative near
// b = 1, doubled. Added to the tolerance at the scene's largest α, capped at 1 % (the bound's cap).
inline constexpr float kPowTolerancePerShininess = 6.6e-7f;

struct CheckOptions {
  std::vector<ShadingMethod> methods{std::begin(kAllShadingMethods), std::end(kAllShadingMethods)};
  // On the pixel error defined above; the comparison adds the pow term (MethodCheck::tolerance)
  // unless told not to (a tolerance given on the command line is taken as it is).
  float tolerance = kUntexturedTolerance;
  bool addPowTolerance = true;
  // Pixels above tolerance allowed, as a fraction of the compared pixels (rounding at hard steps
  // that no mask covers: triangle edges in flat shading, depth edges between objects).
  double allowedMismatchFraction = 0.002;
  // Pixels covered in one image only allowed, as a fraction of the covered pixels (at least 8):
  // 0 are measured on lavapipe in every hard case and shipped scene; Vulkan's minimum of 4
  // sub-pixel bits (lavapipe has 8) may move a silhouette pixel, so a little slack stays.
  double allowedCoverageFraction = 0.002;
  // > 0: also mask pixels whose 8-neighbourhood in the reference jumps by more than this (in the
  // pixel-error unit): the bands where a step is expected (α = 0 at r·o = 0, a hard spot edge),
  // where a rounding difference moves the step by a pixel.
  float stepMask = 0.0f;
  // > 0: also mask pixels within this many pixels of the projection of every point and spot light
  // (a light on the surface: the value there depends on the last bit of the position).
  float lightMask = 0.0f;
  bool compare = true;             // false: NaN/Inf, negatives and the bound only
  std::optional<float> exactValue; // every covered pixel's r, g and b must equal this exactly
  std::uint32_t naive = 0;         // gpu::kNaive* bits: render with a negative-control variant
  const std::vector<Mesh> *meshes = nullptr; // meshes[i] for objects[i] (uploadScene); the CPU
                                             // reference builds meshes from MeshDesc only, so
                                             // custom meshes are not compared with it
  bool keepImages = false;                   // keep the GPU and reference images in the result
};

struct PixelSample {
  glm::uvec2 pixel{0};
  glm::vec3 gpu{0.0f};
  glm::vec3 reference{0.0f};
  float error = 0.0f;
};

// What a bit-pattern scan of one image finds.
struct FloatScan {
  std::size_t covered = 0;  // pixels that are not the sentinel background
  std::size_t nan = 0;      // channels (of all four, every pixel) that are NaN
  std::size_t inf = 0;      // ... ±Inf
  std::size_t negative = 0; // finite channels < 0 in covered pixels
  float mostNegative = 0.0f;
  std::optional<glm::uvec2> firstNonFinite, mostNegativePixel;
};

struct MethodCheck {
  ShadingMethod method = ShadingMethod::Phong;
  FloatScan scan;
  glm::vec3 bound{0.0f};      // the analytic bound, per channel, with its slack
  float maxValue = 0.0f;      // largest finite covered channel value
  std::size_t aboveBound = 0; // covered pixels with a channel above the bound
  std::size_t notExact = 0;   // covered pixels differing from CheckOptions::exactValue
  bool compared = false;      // whether the reference comparison ran
  std::string notCompared;    // why not, where CheckOptions::compare asked for it
  std::size_t comparedPixels = 0, maskedPixels = 0, coverageDiff = 0, aboveTolerance = 0;
  std::size_t shadowBandPixels = 0; // of maskedPixels: in the shadow band (top of this file)
  float tolerance = 0.0f;           // the one applied: CheckOptions::tolerance plus the pow term
  float maxError = 0.0f, p999Error = 0.0f; // after the shift allowance (top of this file)
  float rawMaxError = 0.0f;                // without it, for information
  // The pixel to look at: the first non-finite one, else the most negative, else the most over
  // the bound, else the largest comparison error, else the largest value.
  std::optional<PixelSample> worst;
  std::vector<std::string> failures;
  ImageF gpu, reference; // when CheckOptions::keepImages
  bool passed() const { return failures.empty(); }
};

struct CheckResult {
  std::vector<MethodCheck> methods;
  bool passed() const;
};

// Renders and checks `scene` (see the top of this file) in the session's scene and target, which
// hold it afterwards. Any Vulkan validation message the session counts meanwhile is left to the
// caller to report.
CheckResult checkScene(GpuSession &session, const Scene &scene, const CheckOptions &options = {});

// ---- the pieces, usable on their own (and self-tested) ------------------------------------------

// Exponent all ones: NaN or ±Inf. By bits, so that no compiler assumption about NaN folds it away.
inline bool isNonFinite(float v) {
  return (std::bit_cast<std::uint32_t>(v) & 0x7f800000u) == 0x7f800000u;
}
inline bool isNaNBits(float v) {
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(v);
  return (bits & 0x7f800000u) == 0x7f800000u && (bits & 0x007fffffu) != 0u;
}
// A pixel is background only if it is exactly the sentinel with alpha 0.
inline bool isCovered(const glm::vec4 &p) {
  return !(p.r == kBackgroundSentinel && p.g == kBackgroundSentinel && p.b == kBackgroundSentinel &&
           p.a == 0.0f);
}

FloatScan scanImage(const ImageF &image);

// Every rule at the top of this file applied to a rendered image `gpu` (background = the
// sentinel) against `bound` and, when given, the reference `ref`: what checkScene does per
// pipeline once it has the images. Each rule adds its own line to MethodCheck::failures.
// `shadowBand` (per pixel, 1 = masked) is the reference's (RasterReferenceResult::shadowBand).
MethodCheck checkImage(const Scene &scene, ShadingMethod method, const ImageF &gpu,
                       const ImageF *ref, const glm::vec3 &bound, const CheckOptions &options,
                       const std::vector<std::uint8_t> *shadowBand = nullptr);

// Σ_lights ka·Ia + (kd·Id + ks·Is·(1 + min(4e-7·α, 0.01)))·f_max, maximised over the objects'
// materials and the environment's brightest radiance (the sky seen behind them and mixed in by
// reflection and refraction; mix(c, sky, k) ≤ max(c, sky)), with a relative slack of 1e-4 and an
// absolute one of 1e-6 for float rounding (the pow factor allows the Vulkan precision of pow,
// about 3.3e-7·α relative). f_max is 1 for directional lights and 1/max(a + b·d + c·d², 1e-8) at d
// = the larger of the shader's clamp 1e-4 and the distance from the light to the object's world
// bounding box. A channel whose bound overflows a float is +Inf.
glm::vec3 analyticBound(const Scene &scene, const std::vector<Mesh> *meshes = nullptr);

// The scene as checkScene renders it: the background replaced by the sentinel, one sample per
// pixel (an MSAA resolve would blend the sentinel into edge pixels).
Scene withSentinelBackground(const Scene &scene);

// describe, describeDetails and checkJson (check_report.h) tell a MethodCheck.

// ---- the hard-case table ------------------------------------------------------------------------

struct HardCase {
  std::string file;   // file name under tests/hard/, e.g. "light_behind.json"
  std::string probes; // one line: what it probes
  CheckOptions options;
  std::uint32_t catches = 0; // gpu::kNaive* bits whose variant must FAIL this case (the negative
                             // controls); the guarded pipelines must pass it
  // The expected outcome: every pipeline passes, except these, which fail on lavapipe today for
  // the reason given (a bug found and reported, docs/robustness.md "Found"). The test expects
  // them to fail there until the fix lands, and then asks for the entry to be removed.
  std::vector<ShadingMethod> knownFailures;
  std::string knownIssue;
  bool knownToFail(ShadingMethod m) const;
};

const std::vector<HardCase> &hardCases();

// Scenes that sample textures or an image environment are compared under these (the GPU filters
// with 8 sub-texel bits, decodes sRGB approximately and approximates the LOD; docs/textures.md).
inline constexpr float kTextureTolerance = 0.02f;
inline constexpr double kTextureMismatchFraction = 0.01;

// The options for a scene that is not a hard case: the defaults, with the texture tolerance when
// the scene samples a texture or an image environment.
CheckOptions defaultCheckOptions(const Scene &scene);
// The settings for a scene file by its file name (the path's last component), or null.
const HardCase *findHardCase(std::string_view fileName);
// What `check` (and the Python module's check) uses for the scene at `path`: its hard case's
// options, else defaultCheckOptions; only the method `only` when given; `tolerance` in place of
// the tolerance and its pow term when given.
CheckOptions checkOptionsFor(const HardCase *hardCase, const Scene &scene,
                             std::optional<ShadingMethod> only, std::optional<float> tolerance);

} // namespace sl
