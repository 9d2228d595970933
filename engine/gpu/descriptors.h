#pragma once
// Descriptor set layouts, pools and writes. shadelab binds set 0 (frame, objects, faces, …) and
// set 1 (the draw's material texture), whose bindings are the constants of
// shaders/include/shadelab/config.h.
#include <cstdint>
#include <vector>

#include <vulkan/vulkan.h>

#include "gpu/buffer.h"
#include "gpu/context.h"

namespace sl {

struct DescriptorBinding {
  std::uint32_t binding;
  VkDescriptorType type;
  VkShaderStageFlags stages;
};

VkDescriptorSetLayout createDescriptorSetLayout(const GpuContext &c,
                                                const std::vector<DescriptorBinding> &bindings);

// A pool sized for `sets` sets of exactly these bindings.
VkDescriptorPool createDescriptorPool(const GpuContext &c,
                                      const std::vector<DescriptorBinding> &bindings,
                                      std::uint32_t sets);
VkDescriptorSet allocateDescriptorSet(const GpuContext &c, VkDescriptorPool pool,
                                      VkDescriptorSetLayout layout);

// Points `binding` of `set` (a uniform texel buffer) at `view`.
void writeTexelBufferDescriptor(const GpuContext &c, VkDescriptorSet set, std::uint32_t binding,
                                VkBufferView view);

// Points `binding` of `set` at an image in SHADER_READ_ONLY_OPTIMAL with its sampler.
void writeImageDescriptor(const GpuContext &c, VkDescriptorSet set, std::uint32_t binding,
                          VkImageView view, VkSampler sampler);

// Points `binding` of `set` at the whole of `buffer`.
void writeBufferDescriptor(const GpuContext &c, VkDescriptorSet set, std::uint32_t binding,
                           VkDescriptorType type, const Buffer &buffer);

} // namespace sl
