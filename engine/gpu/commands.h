#pragma once
// Command submission: one-shot command buffers for uploads and readbacks (submitted and waited
// for at once), and FrameCommands, one command buffer and fence per frame in flight.
#include <vulkan/vulkan.h>

#include "gpu/context.h"

namespace sl {

VkCommandBuffer beginOneShot(const GpuContext &c);
void endOneShot(const GpuContext &c, VkCommandBuffer cmd); // submits, waits, frees

struct FrameCommands {
  VkCommandPool pool = VK_NULL_HANDLE;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  VkFence fence = VK_NULL_HANDLE; // signalled when the last submission finished
};

FrameCommands createFrameCommands(const GpuContext &c);
void destroyFrameCommands(const GpuContext &c, FrameCommands &f);
VkCommandBuffer beginFrame(const GpuContext &c, FrameCommands &f); // waits for the previous use
void submitFrame(const GpuContext &c, FrameCommands &f);           // submits, signals the fence
void waitFrame(const GpuContext &c, FrameCommands &f);

// A pipeline barrier for one memory dependency (synchronization2).
void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                   VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess);

} // namespace sl
