#pragma once
// Sampled textures from plain texel data: an image of a given format filled level by level from
// host memory through a staging buffer, with the levels that were not given generated on the GPU
// by linear blits. Knows no scene type: render/scene_textures.h turns an sl::TextureImage and a
// TextureRef into these calls. The caller owns the returned image (destroyImage).
#include <cstddef>
#include <cstdint>
#include <span>

#include <vulkan/vulkan.h>

#include "gpu/context.h"
#include "gpu/image.h"

namespace sl {

// One mip level's texels, tightly packed rows top to bottom, in the format of the upload.
struct TexturePixels {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  const void *data = nullptr;
  std::size_t size = 0; // bytes
};

// Whether the device can blit `format` with linear filtering (GPU mip generation).
bool canBlitLinear(const GpuContext &c, VkFormat format);

// A new image of `mipLevels` levels in `format`: levels [0, given.size()) copied from `given`
// (level k + 1 halving level k, rounding down, as in a full chain), the rest blitted each from
// the one above with VK_FILTER_LINEAR (the caller checks canBlitLinear when given.size() <
// mipLevels). Every level is left in SHADER_READ_ONLY_OPTIMAL, visible to fragment and compute
// shaders. Usage: SAMPLED, TRANSFER_DST and TRANSFER_SRC (the blits read levels; tests read them
// back). Submits and waits (one-shot).
Image createMipmappedTexture(const GpuContext &c, VkFormat format, std::uint32_t mipLevels,
                             std::span<const TexturePixels> given);

// The device's anisotropy limit, or 1 when samplerAnisotropy is not enabled.
float maxAnisotropy(const GpuContext &c);

// The anisotropy the renderer gives a material that asks for `requested`: 1 on CPU devices
// (lavapipe) unless the environment sets SHADELAB_CPU_ANISOTROPY=1. Lavapipe's anisotropic filter
// (Mesa 22.3) takes time in proportion to the footprint where a texture is minified past its last
// mip level: a 960×400 frame of a wall tiled 30000× took 12 s instead of 0.5 s, and a random
// hard-case scene (uv scale 1e5 on a 1e-3 object) did not finish in minutes. Elsewhere the
// sampler clamps it to maxAnisotropy.
float renderAnisotropy(const GpuContext &c, float requested);

} // namespace sl
