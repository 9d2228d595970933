#include "gpu/samplers.h"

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
  return set;
}

void destroySamplerSet(const GpuContext &c, SamplerSet &set) {
  for (VkSampler &s : set.samplers) {
    if (s) vkDestroySampler(c.device, s, nullptr);
    s = VK_NULL_HANDLE;
  }
}

} // namespace sl
