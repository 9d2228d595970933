#pragma once
// A CPU reference of Vulkan texture sampling (the specification's "Texel Filtering" and "Wrapping
// Operation"), for the CPU renderers and for the tests that compare GPU sampling with it. No
// Debian library implements Vulkan's exact wrap, filter and mip-selection rules, hence this one.
//
// Conventions: uv (0, 0) is the top-left corner of texel (0, 0), (1, 1) the bottom-right corner
// of the last texel; texel (i, j) has its centre at ((i + 0.5) / W, (j + 0.5) / H). Values are
// linear RGBA: sRGB texels are decoded with the exact curve before filtering, as the GPU does.
//
// Expected agreement with a GPU, from the precision limits it reports (measured on lavapipe in
// tests/test_gpu_texture.cpp, from identical texel values):
// - nearest: bit-exact when u·W and v·H are at least 1e-3 texel away from an integer (on a texel
//   edge floor may go either way); power-of-two sizes keep u·W exact in float;
// - linear: a weight may be quantised to subTexelPrecisionBits (8: 1/512 per axis when rounded),
//   so |GPU − CPU| ≤ (largest difference among the four texels)/256; lavapipe's float path stays
//   within 6e-8, but it filters UNORM8 with repeat or clamp-to-edge in 8-bit fixed point, which
//   adds up to about one code (measured 0.0068 in all);
// - trilinear: in addition the level blend may be quantised to mipmapPrecisionBits (lavapipe
//   reports 4: 1/32 of the difference between the two levels' samples);
// - sRGB decode: the exact curve here; lavapipe approximates it (measured within 0.35 of a code
//   step, 1.2e-3 in linear), UNORM decodes within one float ulp of b/255.
// Anisotropic filtering is not modelled: the reference is isotropic.
#include <array>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "core/result.h"
#include "scene/scene.h"

namespace sl {

// One mip level, linear RGBA, top row first (texel (x, y) at texels[y · width + x]).
struct CpuTextureLevel {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::vector<glm::vec4> texels;
  glm::vec4 texel(std::uint32_t x, std::uint32_t y) const { return texels[y * width + x]; }
};

// A texture as the GPU holds it: level 0 decoded from the image, then (with mipmaps) the full
// chain down to 1×1. `encoding` is the storage format every level is rounded to.
struct CpuTexture {
  std::vector<CpuTextureLevel> levels;
  TextureImage::Encoding encoding = TextureImage::Encoding::Srgb8;
};

// floor(log2(max(width, height))) + 1: the levels of a full chain (each side halves, rounding
// down, and stops at 1), as uploadTexture (render/scene_textures.h) creates them.
std::uint32_t mipLevelCount(std::uint32_t width, std::uint32_t height);

// Decodes `image` (Srgb8 with the exact curve, Unorm8 as b/255, Float32 as is). With `mipmaps`,
// builds levels 1.. as vkCmdBlitImage with VK_FILTER_LINEAR builds them from the level above:
// each destination texel is a bilinear sample, clamped to the edge, of the source at the same
// relative position; every level is then rounded to the image's encoding (an 8-bit level is
// stored as 8 bits and the next level is made from the rounded values). For an exact halving this
// is the 2×2 box average of the linear values; for an odd side (5 → 2) the blit's weights are
// (0.25, 0.75) and (0.75, 0.25) around source texels 1 and 3, so texels 0 and 4 weigh less and
// the result is not a box filter. Errors: an empty image or one whose data size does not match.
Result<CpuTexture> makeCpuTexture(const TextureImage &image, bool mipmaps);

// Whether `image` has texels and exactly width·height·4 bytes (Srgb8, Unorm8) or floats
// (Float32). One-line errors naming the image.
Result<void> checkTextureImage(const TextureImage &image);

// One level in the image's storage encoding (what uploadTexture's CPU fallback uploads).
TextureImage encodeTextureLevel(const CpuTextureLevel &level, TextureImage::Encoding encoding);

// Exact sRGB curve (IEC 61966-2-1), linear → encoded, both in [0, 1]; 0 and 1 map exactly.
double linearToSrgb(double linear);
// Rounds a linear value to its nearest 8-bit sRGB code (clamped to [0, 1] first).
std::uint8_t encodeSrgb8(double linear);
// Rounds a linear value in [0, 1] to its nearest 8-bit code (clamped first).
std::uint8_t encodeUnorm8(double value);

// The sampling state a TextureRef carries (the rest of TextureRef says where uv comes from).
struct SamplerDesc {
  std::array<WrapMode, 2> wrap{WrapMode::Repeat, WrapMode::Repeat}; // u, v
  TextureFilter filter = TextureFilter::Trilinear;
  BorderColor border = BorderColor::OpaqueBlack;
};
SamplerDesc samplerDesc(const TextureRef &ref);

// wrapTexel's answer for a texel outside the image under WrapMode::Border.
inline constexpr int kBorderTexel = -1;

// Wraps integer texel index `i` into [0, size) by the specification's formulas, with a floor-based
// mod (C's % is wrong for negative i): repeat i mod size; mirror (size − 1) − mirror((i mod
// 2·size) − size) with mirror(a) = a ≥ 0 ? a : −(1 + a); clamp to [0, size − 1]; border:
// kBorderTexel when i is outside [0, size). `size` ≥ 1.
int wrapTexel(std::int64_t i, int size, WrapMode mode);

// Vulkan's stock float border colours, linear RGBA (never sRGB-decoded).
glm::vec4 borderColor(BorderColor border);

// Samples `texture` at `uv` as a Vulkan sampler made by createTextureSampler (render/scene_textures.h) with
// textureLod(uv, lod) does:
// - nearest: texel (floor(u·W), floor(v·H)) of level 0;
// - linear: bilinear at (u·W − 0.5, v·H − 0.5) on level 0, four wrapped texels;
// - trilinear: lod clamped to [0, levels − 1], bilinear on levels floor(lod) and floor(lod) + 1
//   (clamped), blended by fract(lod). A texture without mipmaps has one level.
// Nearest and linear ignore `lod` (their samplers have maxLod 0). A NaN coordinate samples as 0,
// a NaN lod as 0. Computed in double.
glm::vec4 sampleTexture(const CpuTexture &texture, const SamplerDesc &sampler, glm::vec2 uv,
                        float lod);

// The isotropic level of detail the specification defines for implicit-LOD sampling: log2 of the
// larger of |∂uv/∂x| and |∂uv/∂y| measured in level-0 texels. −∞ for a zero (or NaN) footprint,
// which sampleTexture clamps to level 0. GPUs may approximate the lengths (within the spec's
// bounds), so a reference renderer comparing near a level boundary should allow for it.
float textureLodFromDerivatives(const CpuTexture &texture, glm::vec2 dUvDx, glm::vec2 dUvDy);

} // namespace sl
