#include "gpu/texture.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <string_view>
#include <vector>

#include "gpu/buffer.h"
#include "gpu/commands.h"

namespace sl {

namespace {

constexpr VkPipelineStageFlags2 kTransferStages =
    VK_PIPELINE_STAGE_2_COPY_BIT | VK_PIPELINE_STAGE_2_BLIT_BIT;
// Textures are sampled by the renderer's fragment shaders and by compute (tests, post passes).
constexpr VkPipelineStageFlags2 kSamplingStages =
    VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;

// One mip level's barrier: the blits move level by level.
VkImageMemoryBarrier2 levelBarrier(const Image &image, std::uint32_t level, VkImageLayout from,
                                   VkImageLayout to, VkPipelineStageFlags2 srcStage,
                                   VkAccessFlags2 srcAccess, VkPipelineStageFlags2 dstStage,
                                   VkAccessFlags2 dstAccess) {
  return imageBarrier(image, level, 1, from, to, srcStage, srcAccess, dstStage, dstAccess);
}

void pipelineBarrier(VkCommandBuffer cmd, const std::vector<VkImageMemoryBarrier2> &barriers) {
  const VkDependencyInfo dep{.sType = VK_STRUCTURE_TYPE_DEPENDENCY_INFO,
                             .imageMemoryBarrierCount = std::uint32_t(barriers.size()),
                             .pImageMemoryBarriers = barriers.data()};
  vkCmdPipelineBarrier2(cmd, &dep);
}

VkExtent2D levelExtent(VkExtent2D base, std::uint32_t level) {
  return {std::max(base.width >> level, 1u), std::max(base.height >> level, 1u)};
}

// Level k − 1 → level k with a linear-filtered blit; level k − 1 must be in TRANSFER_SRC.
void blitLevel(VkCommandBuffer cmd, const Image &image, std::uint32_t level) {
  const VkExtent2D src = levelExtent(image.extent, level - 1),
                   dst = levelExtent(image.extent, level);
  const VkImageBlit2 region{
      .sType = VK_STRUCTURE_TYPE_IMAGE_BLIT_2,
      .srcSubresource = {.aspectMask = VK_IMAGE_ASPECT_COLOR_BIT,
                         .mipLevel = level - 1,
                         .layerCount = 1},
      .srcOffsets = {{0, 0, 0}, {std::int32_t(src.width), std::int32_t(src.height), 1}},
      .dstSubresource = {.aspectMask = VK_IMAGE_ASPECT_COLOR_BIT,
                         .mipLevel = level,
                         .layerCount = 1},
      .dstOffsets = {{0, 0, 0}, {std::int32_t(dst.width), std::int32_t(dst.height), 1}}};
  const VkBlitImageInfo2 info{.sType = VK_STRUCTURE_TYPE_BLIT_IMAGE_INFO_2,
                              .srcImage = image.image,
                              .srcImageLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                              .dstImage = image.image,
                              .dstImageLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                              .regionCount = 1,
                              .pRegions = &region,
                              .filter = VK_FILTER_LINEAR};
  vkCmdBlitImage2(cmd, &info);
}

// The staging buffer holding every given level back to back, and the copy of each.
Buffer stageLevels(const GpuContext &c, std::span<const TexturePixels> given,
                   std::vector<VkBufferImageCopy> &copies) {
  VkDeviceSize total = 0;
  for (const TexturePixels &level : given) total += level.size;
  Buffer staging = createBuffer(c, total, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUse::HostVisible);
  VkDeviceSize offset = 0;
  for (std::uint32_t k = 0; k < given.size(); ++k) {
    std::memcpy(static_cast<char *>(staging.mapped) + offset, given[k].data, given[k].size);
    copies.push_back({.bufferOffset = offset,
                      .imageSubresource = {.aspectMask = VK_IMAGE_ASPECT_COLOR_BIT,
                                           .mipLevel = k,
                                           .layerCount = 1},
                      .imageExtent = {given[k].width, given[k].height, 1}});
    offset += given[k].size;
  }
  return staging;
}

} // namespace

bool canBlitLinear(const GpuContext &c, VkFormat format) {
  return supportsFormat(c, format,
                        VK_FORMAT_FEATURE_BLIT_SRC_BIT | VK_FORMAT_FEATURE_BLIT_DST_BIT |
                            VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT);
}

Image createMipmappedTexture(const GpuContext &c, VkFormat format, std::uint32_t mipLevels,
                             std::span<const TexturePixels> given) {
  const VkExtent2D extent{given[0].width, given[0].height};
  Image image = createImage2D(c, format, extent,
                              VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
                                  VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                              mipLevels);
  std::vector<VkBufferImageCopy> copies;
  Buffer staging = stageLevels(c, given, copies);

  VkCommandBuffer cmd = beginOneShot(c);
  // Copies and blits write every level, so all of them start in TRANSFER_DST.
  transitionImage(cmd, image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                  VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE, kTransferStages,
                  VK_ACCESS_2_TRANSFER_WRITE_BIT);
  vkCmdCopyBufferToImage(cmd, staging.buffer, image.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                         std::uint32_t(copies.size()), copies.data());
  std::vector<VkImageLayout> layouts(mipLevels, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
  for (std::uint32_t k = std::uint32_t(given.size()); k < mipLevels; ++k) {
    // The level above was just written (copy or blit); the blit reads it.
    pipelineBarrier(cmd, {levelBarrier(image, k - 1, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                                       VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, kTransferStages,
                                       VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_BLIT_BIT,
                                       VK_ACCESS_2_TRANSFER_READ_BIT)});
    layouts[k - 1] = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    blitLevel(cmd, image, k);
  }
  std::vector<VkImageMemoryBarrier2> toShader;
  for (std::uint32_t k = 0; k < mipLevels; ++k)
    toShader.push_back(levelBarrier(image, k, layouts[k], VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                                    kTransferStages, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                                    kSamplingStages, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT));
  pipelineBarrier(cmd, toShader);
  endOneShot(c, cmd);
  destroyBuffer(c, staging);
  return image;
}

float maxAnisotropy(const GpuContext &c) {
  return c.hasAnisotropy ? c.properties.limits.maxSamplerAnisotropy : 1.0f;
}

float renderAnisotropy(const GpuContext &c, float requested) {
  if (c.properties.deviceType != VK_PHYSICAL_DEVICE_TYPE_CPU) return requested;
  const char *allow = std::getenv("SHADELAB_CPU_ANISOTROPY");
  return allow && std::string_view(allow) == "1" ? requested : 1.0f;
}

} // namespace sl
