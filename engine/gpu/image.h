#pragma once
// 2D images (and 2D arrays) with their own memory and one view covering every mip level and
// layer, plus layout
// transitions and sampled-texture upload through a staging buffer.
#include <cstdint>

#include <vulkan/vulkan.h>

#include "gpu/context.h"

namespace sl {

struct Image {
  VkImage image = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;
  VkFormat format = VK_FORMAT_UNDEFINED;
  VkExtent2D extent{};
  std::uint32_t mipLevels = 1;
  VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT;
  std::uint32_t layers = 1; // > 1: `view` is a 2D-array view
};

Image createImage2D(const GpuContext &c, VkFormat format, VkExtent2D extent,
                    VkImageUsageFlags usage, std::uint32_t mipLevels = 1,
                    VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT);
// A 2D array of `layers` layers, one mip level; `view` covers every layer (VK_IMAGE_VIEW_TYPE_2D_
// ARRAY, even for one layer, as sampler2DArray* needs).
Image createImage2DArray(const GpuContext &c, VkFormat format, VkExtent2D extent,
                         std::uint32_t layers, VkImageUsageFlags usage);
// A 2D view of one layer (an attachment for rendering into it); the caller destroys it.
VkImageView createLayerView(const GpuContext &c, const Image &image, std::uint32_t layer);
void destroyImage(const GpuContext &c, Image &image);

// A layout-transition barrier (synchronization2) for mip levels [baseLevel, baseLevel + levels),
// every layer.
VkImageMemoryBarrier2 imageBarrier(const Image &image, std::uint32_t baseLevel,
                                   std::uint32_t levels, VkImageLayout from, VkImageLayout to,
                                   VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                                   VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess);

// Whole-image layout transition (synchronization2), all mip levels.
void transitionImage(VkCommandBuffer cmd, const Image &image, VkImageLayout from, VkImageLayout to,
                     VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                     VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess);

// A sampled texture from tightly packed texels of `format` (level 0 only), left in
// SHADER_READ_ONLY_OPTIMAL.
Image createTexture2D(const GpuContext &c, VkFormat format, VkExtent2D extent, const void *texels,
                      VkDeviceSize byteSize);

// Whether the device can use `format` with these optimal-tiling features.
bool supportsFormat(const GpuContext &c, VkFormat format, VkFormatFeatureFlags features);

} // namespace sl
