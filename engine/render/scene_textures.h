#pragma once
// Scene textures on the GPU: an sl::TextureImage (scene.h) uploaded into a sampled image, with a
// mip chain generated on the GPU (gpu/texture.h, which takes plain texels), and the sampler a
// TextureRef asks for. The CPU reference of what these sample is texture/texture_sampler.h;
// tests/test_gpu_texture.cpp compares the two. The caller owns the returned image and sampler
// (destroyImage, vkDestroySampler).
#include <cstdint>
#include <vector>

#include <vulkan/vulkan.h>

#include "core/result.h"
#include "gpu/context.h"
#include "gpu/image.h"
#include "gpu/texture.h"
#include "scene/scene.h"

namespace sl {

// R8G8B8A8_SRGB (decoded to linear by the sampler, before filtering), R8G8B8A8_UNORM,
// R32G32B32A32_SFLOAT.
VkFormat textureFormat(TextureImage::Encoding encoding);

// Uploads `image` through a staging buffer. With `mipmaps`, the full chain (mipLevelCount in
// texture_sampler.h) is generated on the GPU by a vkCmdBlitImage with VK_FILTER_LINEAR from each
// level to the next (for sRGB the blit filters in linear and re-encodes); if the format cannot be
// blitted with linear filtering on this device, the chain is built on the CPU the same way
// (makeCpuTexture) and uploaded with the base. Every level is left in SHADER_READ_ONLY_OPTIMAL,
// visible to fragment and compute shaders. Usage: SAMPLED, TRANSFER_DST and TRANSFER_SRC (the
// blits read levels; tests read them back). Submits and waits (one-shot).
// Errors: a malformed image (empty, wrong data size) or a format the device cannot sample. A
// format without SAMPLED_IMAGE_FILTER_LINEAR uploads, but only a nearest sampler may read it.
Result<Image> uploadTexture(const GpuContext &c, const TextureImage &image, bool mipmaps);

// Uploads levels given in full (level k + 1 halving level k, rounding down, as in a full chain),
// all in the encoding of levels[0]. The CPU fallback of uploadTexture; also for precomputed mips.
Result<Image> uploadTextureLevels(const GpuContext &c, const std::vector<TextureImage> &levels);

// The sampler for `ref` (wrap per axis, filter, anisotropy, border) on an image of `mipLevels`
// levels. Nearest: NEAREST min/mag, mipmap NEAREST, maxLod 0; linear: LINEAR, maxLod 0 (both use
// level 0 only, whatever the image holds); trilinear: LINEAR with mipmap LINEAR, maxLod =
// mipLevels. Anisotropy min(ref.anisotropy, maxAnisotropy(c)), enabled only when that exceeds 1
// and the filter is trilinear (anisotropic filtering chooses mip levels, which nearest and linear
// must not use). Border colours are the stock VK_BORDER_COLOR_FLOAT_* (linear, so no
// custom-border-colour extension is needed).
VkSampler createTextureSampler(const GpuContext &c, const TextureRef &ref, std::uint32_t mipLevels);

} // namespace sl
