#include "gpu/samplers.h"

#include "gpu/image.h"
#include "gpu/vk_check.h"

namespace sl {

const char *toString(StockSampler s) {
  static const char *const kNames[] = {"nearest-repeat", "linear-repeat", "nearest-mirror",
                                       "linear-mirror",  "nearest-clamp", "linear-clamp",
                                       "nearest-border", "linear-border"};
  return kNames[std::size_t(s)];
}

SamplerSet createSamplerSet(const GpuContext &c) {
  SamplerSet set;
  const VkSamplerAddressMode modes[] = {
      VK_SAMPLER_ADDRESS_MODE_REPEAT, VK_SAMPLER_ADDRESS_MODE_MIRRORED_REPEAT,
      VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER};
  for (std::size_t i = 0; i < set.samplers.size(); ++i) {
    const bool linear = i % 2 == 1;
    const VkFilter filter = linear ? VK_FILTER_LINEAR : VK_FILTER_NEAREST;
    const VkSamplerAddressMode mode = modes[i / 2];
    const VkSamplerCreateInfo info{.sType = VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO,
                                   .magFilter = filter,
                                   .minFilter = filter,
                                   .mipmapMode = linear ? VK_SAMPLER_MIPMAP_MODE_LINEAR
                                                        : VK_SAMPLER_MIPMAP_MODE_NEAREST,
                                   .addressModeU = mode,
                                   .addressModeV = mode,
                                   .addressModeW = mode,
                                   .maxLod = VK_LOD_CLAMP_NONE,
                                   .borderColor = VK_BORDER_COLOR_FLOAT_OPAQUE_BLACK};
    VK_CHECK(vkCreateSampler(c.device, &info, nullptr, &set.samplers[i]));
  }
  set.shadowLinear =
      supportsFormat(c, VK_FORMAT_D32_SFLOAT, VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT);
  const VkFilter filter = set.shadowLinear ? VK_FILTER_LINEAR : VK_FILTER_NEAREST;
  const VkSamplerCreateInfo shadow{.sType = VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO,
                                   .magFilter = filter,
                                   .minFilter = filter,
                                   .mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST,
                                   .addressModeU = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER,
                                   .addressModeV = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER,
                                   .addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE,
                                   .compareEnable = VK_TRUE,
                                   .compareOp = VK_COMPARE_OP_LESS_OR_EQUAL,
                                   .maxLod = 0.0f,
                                   .borderColor = VK_BORDER_COLOR_FLOAT_OPAQUE_WHITE};
  VK_CHECK(vkCreateSampler(c.device, &shadow, nullptr, &set.shadowCompare));
  return set;
}

void destroySamplerSet(const GpuContext &c, SamplerSet &set) {
  for (VkSampler &s : set.samplers) {
    if (s) vkDestroySampler(c.device, s, nullptr);
    s = VK_NULL_HANDLE;
  }
  if (set.shadowCompare) vkDestroySampler(c.device, set.shadowCompare, nullptr);
  set.shadowCompare = VK_NULL_HANDLE;
}

} // namespace sl
