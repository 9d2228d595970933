#include "gpu/commands.h"

#include <cstdint>

#include "gpu/vk_check.h"

namespace sl {

VkCommandBuffer beginOneShot(const GpuContext &c) {
  const VkCommandBufferAllocateInfo alloc{.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO,
                                          .commandPool = c.oneShotPool,
                                          .level = VK_COMMAND_BUFFER_LEVEL_PRIMARY,
                                          .commandBufferCount = 1};
  VkCommandBuffer cmd;
  VK_CHECK(vkAllocateCommandBuffers(c.device, &alloc, &cmd));
  const VkCommandBufferBeginInfo begin{.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO,
                                       .flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT};
  VK_CHECK(vkBeginCommandBuffer(cmd, &begin));
  return cmd;
}

void endOneShot(const GpuContext &c, VkCommandBuffer cmd) {
  VK_CHECK(vkEndCommandBuffer(cmd));
  const VkCommandBufferSubmitInfo cmdInfo{.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO,
                                          .commandBuffer = cmd};
  const VkSubmitInfo2 submit{.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO_2,
                             .commandBufferInfoCount = 1,
                             .pCommandBufferInfos = &cmdInfo};
  const VkFenceCreateInfo fenceInfo{.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VkFence fence;
  VK_CHECK(vkCreateFence(c.device, &fenceInfo, nullptr, &fence));
  VK_CHECK(vkQueueSubmit2(c.queue, 1, &submit, fence));
  VK_CHECK(vkWaitForFences(c.device, 1, &fence, VK_TRUE, UINT64_MAX));
  vkDestroyFence(c.device, fence, nullptr);
  vkFreeCommandBuffers(c.device, c.oneShotPool, 1, &cmd);
}

FrameCommands createFrameCommands(const GpuContext &c) {
  FrameCommands f;
  const VkCommandPoolCreateInfo poolInfo{.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO,
                                         .flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT,
                                         .queueFamilyIndex = c.queueFamily};
  VK_CHECK(vkCreateCommandPool(c.device, &poolInfo, nullptr, &f.pool));
  const VkCommandBufferAllocateInfo alloc{.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO,
                                          .commandPool = f.pool,
                                          .level = VK_COMMAND_BUFFER_LEVEL_PRIMARY,
                                          .commandBufferCount = 1};
  VK_CHECK(vkAllocateCommandBuffers(c.device, &alloc, &f.cmd));
  const VkFenceCreateInfo fenceInfo{.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO,
                                    .flags = VK_FENCE_CREATE_SIGNALED_BIT};
  VK_CHECK(vkCreateFence(c.device, &fenceInfo, nullptr, &f.fence));
  return f;
}

void destroyFrameCommands(const GpuContext &c, FrameCommands &f) {
  if (f.fence) vkDestroyFence(c.device, f.fence, nullptr);
  if (f.pool) vkDestroyCommandPool(c.device, f.pool, nullptr); // frees f.cmd
  f = FrameCommands{};
}

VkCommandBuffer beginFrame(const GpuContext &c, FrameCommands &f) {
  waitFrame(c, f);
  VK_CHECK(vkResetFences(c.device, 1, &f.fence));
  VK_CHECK(vkResetCommandBuffer(f.cmd, 0));
  const VkCommandBufferBeginInfo begin{.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO,
                                       .flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT};
  VK_CHECK(vkBeginCommandBuffer(f.cmd, &begin));
  return f.cmd;
}

void submitFrame(const GpuContext &c, FrameCommands &f) {
  VK_CHECK(vkEndCommandBuffer(f.cmd));
  const VkCommandBufferSubmitInfo cmdInfo{.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO,
                                          .commandBuffer = f.cmd};
  const VkSubmitInfo2 submit{.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO_2,
                             .commandBufferInfoCount = 1,
                             .pCommandBufferInfos = &cmdInfo};
  VK_CHECK(vkQueueSubmit2(c.queue, 1, &submit, f.fence));
}

void waitFrame(const GpuContext &c, FrameCommands &f) {
  VK_CHECK(vkWaitForFences(c.device, 1, &f.fence, VK_TRUE, UINT64_MAX));
}

void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                   VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess) {
  const VkMemoryBarrier2 barrier{.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER_2,
                                 .srcStageMask = srcStage,
                                 .srcAccessMask = srcAccess,
                                 .dstStageMask = dstStage,
                                 .dstAccessMask = dstAccess};
  const VkDependencyInfo dep{.sType = VK_STRUCTURE_TYPE_DEPENDENCY_INFO,
                             .memoryBarrierCount = 1,
                             .pMemoryBarriers = &barrier};
  vkCmdPipelineBarrier2(cmd, &dep);
}

} // namespace sl
