#include "render/scene_textures.h"

#include <algorithm>

#include <fmt/format.h>

#include "gpu/vk_check.h"
#include "texture/texture_sampler.h"

namespace sl {

namespace {

using Encoding = TextureImage::Encoding;

std::size_t dataSize(const TextureImage &image) {
  return image.encoding == Encoding::Float32 ? image.floats.size() * sizeof(float)
                                             : image.bytes.size();
}

const void *data(const TextureImage &image) {
  return image.encoding == Encoding::Float32 ? static_cast<const void *>(image.floats.data())
                                             : static_cast<const void *>(image.bytes.data());
}

VkExtent2D levelExtent(VkExtent2D base, std::uint32_t level) {
  return {std::max(base.width >> level, 1u), std::max(base.height >> level, 1u)};
}

// A new image of `mipLevels` levels: the first given.size() levels copied from `given`, the rest
// blitted on the GPU.
Image createAndFill(const GpuContext &c, VkFormat format, std::uint32_t mipLevels,
                    const std::vector<const TextureImage *> &given) {
  std::vector<TexturePixels> pixels;
  for (const TextureImage *level : given)
    pixels.push_back({level->width, level->height, data(*level), dataSize(*level)});
  return createMipmappedTexture(c, format, mipLevels, pixels);
}

const char *formatName(Encoding encoding) {
  switch (encoding) {
  case Encoding::Srgb8:
    return "R8G8B8A8_SRGB";
  case Encoding::Unorm8:
    return "R8G8B8A8_UNORM";
  case Encoding::Float32:
    return "R32G32B32A32_SFLOAT";
  }
  return "?";
}

Result<void> checkSampled(const GpuContext &c, const TextureImage &image) {
  if (!supportsFormat(c, textureFormat(image.encoding),
                      VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT | VK_FORMAT_FEATURE_TRANSFER_DST_BIT))
    return Error{fmt::format("texture '{}': device '{}' cannot sample {} images", image.name,
                             c.chosen.name, formatName(image.encoding))};
  return {};
}

VkSamplerAddressMode addressMode(WrapMode mode) {
  switch (mode) {
  case WrapMode::Repeat:
    return VK_SAMPLER_ADDRESS_MODE_REPEAT;
  case WrapMode::Mirror:
    return VK_SAMPLER_ADDRESS_MODE_MIRRORED_REPEAT;
  case WrapMode::Clamp:
    return VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  case WrapMode::Border:
    return VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER;
  }
  return VK_SAMPLER_ADDRESS_MODE_REPEAT;
}

VkBorderColor vkBorderColor(BorderColor border) {
  switch (border) {
  case BorderColor::TransparentBlack:
    return VK_BORDER_COLOR_FLOAT_TRANSPARENT_BLACK;
  case BorderColor::OpaqueBlack:
    return VK_BORDER_COLOR_FLOAT_OPAQUE_BLACK;
  case BorderColor::OpaqueWhite:
    return VK_BORDER_COLOR_FLOAT_OPAQUE_WHITE;
  }
  return VK_BORDER_COLOR_FLOAT_OPAQUE_BLACK;
}

} // namespace

VkFormat textureFormat(TextureImage::Encoding encoding) {
  switch (encoding) {
  case Encoding::Srgb8:
    return VK_FORMAT_R8G8B8A8_SRGB;
  case Encoding::Unorm8:
    return VK_FORMAT_R8G8B8A8_UNORM;
  case Encoding::Float32:
    return VK_FORMAT_R32G32B32A32_SFLOAT;
  }
  return VK_FORMAT_UNDEFINED;
}

Result<Image> uploadTexture(const GpuContext &c, const TextureImage &image, bool mipmaps) {
  if (Result<void> r = checkTextureImage(image); !r) return r.error();
  const VkFormat format = textureFormat(image.encoding);
  if (Result<void> r = checkSampled(c, image); !r) return r.error();
  const std::uint32_t levels = mipmaps ? mipLevelCount(image.width, image.height) : 1;
  if (levels == 1 || canBlitLinear(c, format)) return createAndFill(c, format, levels, {&image});

  // No linear blit for this format (RGBA32F need not have one): the same chain from the CPU.
  Result<CpuTexture> cpu = makeCpuTexture(image, true);
  if (!cpu) return cpu.error();
  std::vector<TextureImage> lower;
  for (std::size_t k = 1; k < cpu->levels.size(); ++k)
    lower.push_back(encodeTextureLevel(cpu->levels[k], image.encoding));
  std::vector<const TextureImage *> given{&image};
  for (const TextureImage &level : lower) given.push_back(&level);
  return createAndFill(c, format, levels, given);
}

Result<Image> uploadTextureLevels(const GpuContext &c, const std::vector<TextureImage> &levels) {
  if (levels.empty()) return Error{"texture: no levels to upload"};
  const TextureImage &base = levels[0];
  const std::uint32_t full = mipLevelCount(base.width, base.height);
  if (levels.size() > full)
    return Error{fmt::format("texture '{}': {} levels for {}x{} (at most {})", base.name,
                             levels.size(), base.width, base.height, full)};
  std::vector<const TextureImage *> given;
  for (std::uint32_t k = 0; k < levels.size(); ++k) {
    const TextureImage &level = levels[k];
    if (Result<void> r = checkTextureImage(level); !r) return r.error();
    const VkExtent2D want = levelExtent({base.width, base.height}, k);
    if (level.encoding != base.encoding || level.width != want.width || level.height != want.height)
      return Error{fmt::format("texture '{}': level {} is {}x{}, expected {}x{} in the base's "
                               "encoding",
                               base.name, k, level.width, level.height, want.width, want.height)};
    given.push_back(&level);
  }
  if (Result<void> r = checkSampled(c, base); !r) return r.error();
  return createAndFill(c, textureFormat(base.encoding), std::uint32_t(levels.size()), given);
}

VkSampler createTextureSampler(const GpuContext &c, const TextureRef &ref,
                               std::uint32_t mipLevels) {
  const bool nearest = ref.filter == TextureFilter::Nearest;
  const bool trilinear = ref.filter == TextureFilter::Trilinear;
  const VkFilter filter = nearest ? VK_FILTER_NEAREST : VK_FILTER_LINEAR;
  const float anisotropy = std::min(ref.anisotropy, maxAnisotropy(c));
  // Trilinear only: anisotropic filtering picks levels itself, and lavapipe was measured to
  // ignore maxLod 0 with it, which would break "linear samples the base level only".
  const bool anisotropic = trilinear && anisotropy > 1.0f; // false for NaN too
  const VkSamplerCreateInfo info{
      .sType = VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO,
      .magFilter = filter,
      .minFilter = filter,
      .mipmapMode = trilinear ? VK_SAMPLER_MIPMAP_MODE_LINEAR : VK_SAMPLER_MIPMAP_MODE_NEAREST,
      .addressModeU = addressMode(ref.wrap[0]),
      .addressModeV = addressMode(ref.wrap[1]),
      .addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE, // 2D images: unused
      .mipLodBias = 0.0f,
      .anisotropyEnable = anisotropic ? VK_TRUE : VK_FALSE,
      .maxAnisotropy = anisotropic ? anisotropy : 1.0f,
      .compareEnable = VK_FALSE,
      .minLod = 0.0f,
      .maxLod = trilinear ? float(mipLevels) : 0.0f,
      .borderColor = vkBorderColor(ref.border),
      .unnormalizedCoordinates = VK_FALSE};
  VkSampler sampler;
  VK_CHECK(vkCreateSampler(c.device, &info, nullptr, &sampler));
  return sampler;
}

} // namespace sl
