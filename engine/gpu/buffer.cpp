#include "gpu/buffer.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "gpu/commands.h"
#include "gpu/vk_check.h"

namespace sl {

std::uint32_t findMemoryType(const GpuContext &c, std::uint32_t typeBits,
                             VkMemoryPropertyFlags flags) {
  for (std::uint32_t i = 0; i < c.memoryProperties.memoryTypeCount; ++i)
    if ((typeBits & (1u << i)) &&
        (c.memoryProperties.memoryTypes[i].propertyFlags & flags) == flags)
      return i;
  std::fprintf(stderr, "no Vulkan memory type with flags 0x%x\n", flags);
  std::abort();
}

Buffer createBuffer(const GpuContext &c, VkDeviceSize size, VkBufferUsageFlags usage,
                    MemoryUse use) {
  Buffer b;
  b.size = size;
  const VkBufferCreateInfo info{
      .sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO,
      .size = size,
      .usage = usage | (use == MemoryUse::DeviceLocal ? VK_BUFFER_USAGE_TRANSFER_DST_BIT : 0),
      .sharingMode = VK_SHARING_MODE_EXCLUSIVE};
  VK_CHECK(vkCreateBuffer(c.device, &info, nullptr, &b.buffer));
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(c.device, b.buffer, &req);
  const VkMemoryPropertyFlags flags =
      use == MemoryUse::HostVisible
          ? VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT
          : VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
  const VkMemoryAllocateInfo alloc{.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO,
                                   .allocationSize = req.size,
                                   .memoryTypeIndex = findMemoryType(c, req.memoryTypeBits, flags)};
  VK_CHECK(vkAllocateMemory(c.device, &alloc, nullptr, &b.memory));
  VK_CHECK(vkBindBufferMemory(c.device, b.buffer, b.memory, 0));
  if (use == MemoryUse::HostVisible)
    VK_CHECK(vkMapMemory(c.device, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped));
  return b;
}

void destroyBuffer(const GpuContext &c, Buffer &b) {
  if (b.buffer) vkDestroyBuffer(c.device, b.buffer, nullptr);
  if (b.memory) vkFreeMemory(c.device, b.memory, nullptr); // unmaps implicitly
  b = Buffer{};
}

void uploadBuffer(const GpuContext &c, Buffer &dst, const void *data, VkDeviceSize size,
                  VkDeviceSize dstOffset) {
  if (size == 0) return;
  if (dst.mapped) {
    std::memcpy(static_cast<char *>(dst.mapped) + dstOffset, data, size);
    return;
  }
  Buffer staging = createBuffer(c, size, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUse::HostVisible);
  std::memcpy(staging.mapped, data, size);
  VkCommandBuffer cmd = beginOneShot(c);
  const VkBufferCopy region{.srcOffset = 0, .dstOffset = dstOffset, .size = size};
  vkCmdCopyBuffer(cmd, staging.buffer, dst.buffer, 1, &region);
  endOneShot(c, cmd);
  destroyBuffer(c, staging);
}

VkBufferView createTexelView(const GpuContext &c, const Buffer &buffer, VkFormat format,
                             VkDeviceSize offset, VkDeviceSize range) {
  const VkBufferViewCreateInfo info{.sType = VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO,
                                    .buffer = buffer.buffer,
                                    .format = format,
                                    .offset = offset,
                                    .range = range};
  VkBufferView view;
  VK_CHECK(vkCreateBufferView(c.device, &info, nullptr, &view));
  return view;
}

} // namespace sl
