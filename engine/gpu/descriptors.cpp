#include "gpu/descriptors.h"

#include <map>

#include "gpu/vk_check.h"

namespace sl {

VkDescriptorSetLayout createDescriptorSetLayout(const GpuContext &c,
                                                const std::vector<DescriptorBinding> &bindings) {
  std::vector<VkDescriptorSetLayoutBinding> vk;
  for (const DescriptorBinding &b : bindings)
    vk.push_back({.binding = b.binding,
                  .descriptorType = b.type,
                  .descriptorCount = 1,
                  .stageFlags = b.stages});
  const VkDescriptorSetLayoutCreateInfo info{
      .sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO,
      .bindingCount = std::uint32_t(vk.size()),
      .pBindings = vk.data()};
  VkDescriptorSetLayout layout;
  VK_CHECK(vkCreateDescriptorSetLayout(c.device, &info, nullptr, &layout));
  return layout;
}

VkDescriptorPool createDescriptorPool(const GpuContext &c,
                                      const std::vector<DescriptorBinding> &bindings,
                                      std::uint32_t sets) {
  std::map<VkDescriptorType, std::uint32_t> counts;
  for (const DescriptorBinding &b : bindings) counts[b.type] += sets;
  std::vector<VkDescriptorPoolSize> sizes;
  for (auto [type, count] : counts) sizes.push_back({type, count});
  const VkDescriptorPoolCreateInfo info{.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO,
                                        .maxSets = sets,
                                        .poolSizeCount = std::uint32_t(sizes.size()),
                                        .pPoolSizes = sizes.data()};
  VkDescriptorPool pool;
  VK_CHECK(vkCreateDescriptorPool(c.device, &info, nullptr, &pool));
  return pool;
}

VkDescriptorSet allocateDescriptorSet(const GpuContext &c, VkDescriptorPool pool,
                                      VkDescriptorSetLayout layout) {
  const VkDescriptorSetAllocateInfo info{.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO,
                                         .descriptorPool = pool,
                                         .descriptorSetCount = 1,
                                         .pSetLayouts = &layout};
  VkDescriptorSet set;
  VK_CHECK(vkAllocateDescriptorSets(c.device, &info, &set));
  return set;
}

void writeBufferDescriptor(const GpuContext &c, VkDescriptorSet set, std::uint32_t binding,
                           VkDescriptorType type, const Buffer &buffer) {
  const VkDescriptorBufferInfo info{.buffer = buffer.buffer, .offset = 0, .range = VK_WHOLE_SIZE};
  const VkWriteDescriptorSet write{.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET,
                                   .dstSet = set,
                                   .dstBinding = binding,
                                   .descriptorCount = 1,
                                   .descriptorType = type,
                                   .pBufferInfo = &info};
  vkUpdateDescriptorSets(c.device, 1, &write, 0, nullptr);
}

void writeTexelBufferDescriptor(const GpuContext &c, VkDescriptorSet set, std::uint32_t binding,
                                VkBufferView view) {
  const VkWriteDescriptorSet write{.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET,
                                   .dstSet = set,
                                   .dstBinding = binding,
                                   .descriptorCount = 1,
                                   .descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER,
                                   .pTexelBufferView = &view};
  vkUpdateDescriptorSets(c.device, 1, &write, 0, nullptr);
}

void writeImageDescriptor(const GpuContext &c, VkDescriptorSet set, std::uint32_t binding,
                          VkImageView view, VkSampler sampler) {
  const VkDescriptorImageInfo info{.sampler = sampler,
                                   .imageView = view,
                                   .imageLayout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  const VkWriteDescriptorSet write{.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET,
                                   .dstSet = set,
                                   .dstBinding = binding,
                                   .descriptorCount = 1,
                                   .descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                                   .pImageInfo = &info};
  vkUpdateDescriptorSets(c.device, 1, &write, 0, nullptr);
}

} // namespace sl
