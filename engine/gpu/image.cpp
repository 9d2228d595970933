#include "gpu/image.h"

#include <cstring>

#include "gpu/buffer.h"
#include "gpu/commands.h"
#include "gpu/vk_check.h"

namespace sl {

namespace {
bool isDepthFormat(VkFormat f) {
  return f == VK_FORMAT_D32_SFLOAT || f == VK_FORMAT_D16_UNORM ||
         f == VK_FORMAT_D24_UNORM_S8_UINT || f == VK_FORMAT_D32_SFLOAT_S8_UINT;
}
} // namespace

bool supportsFormat(const GpuContext &c, VkFormat format, VkFormatFeatureFlags features) {
  VkFormatProperties props;
  vkGetPhysicalDeviceFormatProperties(c.physicalDevice, format, &props);
  return (props.optimalTilingFeatures & features) == features;
}

namespace {
Image createImage(const GpuContext &c, VkFormat format, VkExtent2D extent, VkImageUsageFlags usage,
                  std::uint32_t mipLevels, VkSampleCountFlagBits samples, std::uint32_t layers,
                  VkImageViewType viewType) {
  Image img;
  img.layers = layers;
  img.format = format;
  img.extent = extent;
  img.mipLevels = mipLevels;
  img.aspect = isDepthFormat(format) ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT;
  const VkImageCreateInfo info{.sType = VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO,
                               .imageType = VK_IMAGE_TYPE_2D,
                               .format = format,
                               .extent = {extent.width, extent.height, 1},
                               .mipLevels = mipLevels,
                               .arrayLayers = layers,
                               .samples = samples,
                               .tiling = VK_IMAGE_TILING_OPTIMAL,
                               .usage = usage,
                               .sharingMode = VK_SHARING_MODE_EXCLUSIVE,
                               .initialLayout = VK_IMAGE_LAYOUT_UNDEFINED};
  VK_CHECK(vkCreateImage(c.device, &info, nullptr, &img.image));
  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(c.device, img.image, &req);
  const VkMemoryAllocateInfo alloc{.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO,
                                   .allocationSize = req.size,
                                   .memoryTypeIndex = findMemoryType(
                                       c, req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT)};
  VK_CHECK(vkAllocateMemory(c.device, &alloc, nullptr, &img.memory));
  VK_CHECK(vkBindImageMemory(c.device, img.image, img.memory, 0));
  const VkImageViewCreateInfo viewInfo{.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO,
                                       .image = img.image,
                                       .viewType = viewType,
                                       .format = format,
                                       .subresourceRange = {.aspectMask = img.aspect,
                                                            .levelCount = mipLevels,
                                                            .layerCount = layers}};
  VK_CHECK(vkCreateImageView(c.device, &viewInfo, nullptr, &img.view));
  return img;
}
} // namespace

Image createImage2D(const GpuContext &c, VkFormat format, VkExtent2D extent,
                    VkImageUsageFlags usage, std::uint32_t mipLevels,
                    VkSampleCountFlagBits samples) {
  return createImage(c, format, extent, usage, mipLevels, samples, 1, VK_IMAGE_VIEW_TYPE_2D);
}

Image createImage2DArray(const GpuContext &c, VkFormat format, VkExtent2D extent,
                         std::uint32_t layers, VkImageUsageFlags usage) {
  return createImage(c, format, extent, usage, 1, VK_SAMPLE_COUNT_1_BIT, layers,
                     VK_IMAGE_VIEW_TYPE_2D_ARRAY);
}

VkImageView createLayerView(const GpuContext &c, const Image &image, std::uint32_t layer) {
  const VkImageViewCreateInfo info{
      .sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO,
      .image = image.image,
      .viewType = VK_IMAGE_VIEW_TYPE_2D,
      .format = image.format,
      .subresourceRange = {
          .aspectMask = image.aspect, .levelCount = 1, .baseArrayLayer = layer, .layerCount = 1}};
  VkImageView view;
  VK_CHECK(vkCreateImageView(c.device, &info, nullptr, &view));
  return view;
}

void destroyImage(const GpuContext &c, Image &img) {
  if (img.view) vkDestroyImageView(c.device, img.view, nullptr);
  if (img.image) vkDestroyImage(c.device, img.image, nullptr);
  if (img.memory) vkFreeMemory(c.device, img.memory, nullptr);
  img = Image{};
}

VkImageMemoryBarrier2 imageBarrier(const Image &image, std::uint32_t baseLevel,
                                   std::uint32_t levels, VkImageLayout from, VkImageLayout to,
                                   VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                                   VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess) {
  return {.sType = VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2,
          .srcStageMask = srcStage,
          .srcAccessMask = srcAccess,
          .dstStageMask = dstStage,
          .dstAccessMask = dstAccess,
          .oldLayout = from,
          .newLayout = to,
          .srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED,
          .dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED,
          .image = image.image,
          .subresourceRange = {.aspectMask = image.aspect,
                               .baseMipLevel = baseLevel,
                               .levelCount = levels,
                               .layerCount = image.layers}};
}

void transitionImage(VkCommandBuffer cmd, const Image &image, VkImageLayout from, VkImageLayout to,
                     VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                     VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess) {
  const VkImageMemoryBarrier2 barrier =
      imageBarrier(image, 0, image.mipLevels, from, to, srcStage, srcAccess, dstStage, dstAccess);
  const VkDependencyInfo dep{.sType = VK_STRUCTURE_TYPE_DEPENDENCY_INFO,
                             .imageMemoryBarrierCount = 1,
                             .pImageMemoryBarriers = &barrier};
  vkCmdPipelineBarrier2(cmd, &dep);
}

Image createTexture2D(const GpuContext &c, VkFormat format, VkExtent2D extent, const void *texels,
                      VkDeviceSize byteSize) {
  Image img = createImage2D(c, format, extent,
                            VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
  Buffer staging =
      createBuffer(c, byteSize, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUse::HostVisible);
  std::memcpy(staging.mapped, texels, byteSize);
  VkCommandBuffer cmd = beginOneShot(c);
  transitionImage(cmd, img, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                  VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_COPY_BIT,
                  VK_ACCESS_2_TRANSFER_WRITE_BIT);
  const VkBufferImageCopy region{
      .imageSubresource = {.aspectMask = VK_IMAGE_ASPECT_COLOR_BIT, .layerCount = 1},
      .imageExtent = {extent.width, extent.height, 1}};
  vkCmdCopyBufferToImage(cmd, staging.buffer, img.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1,
                         &region);
  transitionImage(cmd, img, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                  VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT,
                  VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                  VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  endOneShot(c, cmd);
  destroyBuffer(c, staging);
  return img;
}

} // namespace sl
