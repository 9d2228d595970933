#pragma once
// Cube-map environments (docs/scene-format.md, "environment", "type": "cube"): six square faces,
// resampled once on the CPU, at load time, into the equirectangular image that image
// environments use (shaders/include/shadelab/environment.h). Why not a cube map on the GPU: the
// GPU and the CPU reference then keep one sampling path (one sampler, one descriptor binding, one
// direction → uv mapping); a samplerCube would need a second sampler type, descriptor layout and
// pipeline variant, and a cube-sampling reference of its own.
//
// Face orientation: the Vulkan specification's cube map face selection table ("Cube Map Face
// Selection and Transformations", the same as OpenGL's), applied to the world direction d as a
// samplerCube lookup texture(cube, d) applies it. The largest |d| component picks the face, then
//   face  sc    tc    ma        s = (sc/|ma| + 1)/2, t = (tc/|ma| + 1)/2,
//   +x    −z    −y    x         s along the face image's rows (left → right),
//   −x    +z    −y    x         t down its columns (t = 0: the top row, as files store it).
//   +y    +x    +z    y
//   −y    +x    −z    y
//   +z    +x    −y    z
//   −z    −x    −y    z
// Ties (d on a cube edge or corner) go to x, then y, then z. Seen from the centre of this
// right-handed, y-up world a face appears mirrored left-to-right against its file: the convention
// is RenderMan's left-handed cube; no flip is applied.
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include <glm/glm.hpp>

#include "core/result.h"
#include "scene/scene.h"

namespace sl {

// Faces in Vulkan's layer order; kCubeFaceNames are their scene-file keys.
enum class CubeFace : std::uint32_t {
  PositiveX,
  NegativeX,
  PositiveY,
  NegativeY,
  PositiveZ,
  NegativeZ
};
inline constexpr std::array<std::string_view, 6> kCubeFaceNames{"px", "nx", "py", "ny", "pz", "nz"};

// Where direction d (any length > 0) meets the cube: the face and (s, t) in [0, 1]² on it, by
// the table above. Computed in double.
struct CubeFaceCoord {
  CubeFace face = CubeFace::PositiveX;
  glm::dvec2 st{0.5};
};
CubeFaceCoord cubeFaceCoord(glm::dvec3 d);

// The unit direction that environment.h's equirectUv maps to uv (the inverse of it):
// φ = 2π(u − 0.5), θ = πv, d = (sin θ sin φ, cos θ, −sin θ cos φ).
glm::dvec3 equirectDirection(glm::dvec2 uv);

// The equirectangular image made from faces of faceSize² texels: 4·faceSize × 2·faceSize (about
// the faces' resolution at the equator), shrunk where that passes kMaxTextureExtent or
// kMaxTextureTexels (texture_image.h) to the largest 2h × h that fits. faceSize ≥ 1.
glm::uvec2 equirectSizeForCubeFace(std::uint32_t faceSize);

// What is wrong with a set of faces (in kCubeFaceNames order), if anything: the first face that
// is not square, or whose size differs from the first face's, or holds no valid pixels. The
// message names the file and says the problem ("sky/nx.png is 32x32, but faces.px is 64x64; the
// six faces must be the same size"), for the caller to prefix with the face's field.
struct CubeFacesProblem {
  CubeFace face;
  std::string message;
};
std::optional<CubeFacesProblem> checkCubeFaces(const std::array<TextureImage, 6> &faces);

// Resamples the faces into an equirectangular Float32 image of equirectSizeForCubeFace's size:
// each texel takes the direction through its centre (equirectDirection), and the face it meets is
// sampled bilinearly at (s·N − 0.5, t·N − 0.5), clamped to that face's edge (as a
// VK_FILTER_LINEAR, CLAMP_TO_EDGE sampler on the face alone: neighbouring faces are not blended
// in, so within half a texel of a cube edge a face repeats its edge texels). sRGB faces are
// decoded with the exact curve first. The result's `name` is "cube faces px …"; its `source` is
// left empty (see cubeFacesSource). Errors: checkCubeFaces' problem, prefixed by the face key.
Result<TextureImage> cubeFacesToEquirect(const std::array<TextureImage, 6> &faces);

// TextureImage::source for an equirect made from the face files `paths` (kCubeFaceNames order):
// {"faces": {"px": "PATH", …, "nz": "PATH"}, "colorspace": "srgb"} ("linear" when not colour),
// paths as opened. The scene writer writes it back as a "type": "cube" environment.
std::string cubeFacesSource(const std::array<std::filesystem::path, 6> &paths, bool colour);

} // namespace sl
