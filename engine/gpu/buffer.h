#pragma once
// VkBuffer plus its own VkDeviceMemory (one allocation per buffer: shadelab's buffers are few and
// large). Host-visible buffers stay mapped for their whole life.
#include <cstddef>
#include <cstdint>

#include <vulkan/vulkan.h>

#include "gpu/context.h"

namespace sl {

struct Buffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkDeviceSize size = 0;
  void *mapped = nullptr; // non-null for host-visible buffers
};

enum class MemoryUse {
  DeviceLocal, // filled by uploadBuffer (staging copy) or by the GPU
  HostVisible, // written or read by the CPU directly (uniforms, readback); coherent
};

// A texel view of `range` bytes of `buffer` from `offset` (a multiple of the device's
// minTexelBufferOffsetAlignment, at most 256), for a uniform texel buffer. Destroyed with
// vkDestroyBufferView by the owner, before the buffer.
VkBufferView createTexelView(const GpuContext &c, const Buffer &buffer, VkFormat format,
                             VkDeviceSize offset, VkDeviceSize range);

Buffer createBuffer(const GpuContext &c, VkDeviceSize size, VkBufferUsageFlags usage,
                    MemoryUse use);
void destroyBuffer(const GpuContext &c, Buffer &buffer);

// Copies `size` bytes into a device-local buffer through a temporary staging buffer (one-shot
// submission, waits for completion). A host-visible destination is written directly.
void uploadBuffer(const GpuContext &c, Buffer &dst, const void *data, VkDeviceSize size,
                  VkDeviceSize dstOffset = 0);

std::uint32_t findMemoryType(const GpuContext &c, std::uint32_t typeBits,
                             VkMemoryPropertyFlags flags);

} // namespace sl
