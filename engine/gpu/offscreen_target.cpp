#include "gpu/offscreen_target.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>
#include <cstring>

#include "gpu/commands.h"
#include "core/srgb.h"

namespace sl {

VkFormat toVkFormat(ColorFormat f) {
  switch (f) {
  case ColorFormat::Float32:
    return VK_FORMAT_R32G32B32A32_SFLOAT;
  case ColorFormat::Srgb8:
    return VK_FORMAT_R8G8B8A8_SRGB;
  case ColorFormat::Unorm8:
    return VK_FORMAT_R8G8B8A8_UNORM;
  }
  return VK_FORMAT_UNDEFINED;
}

std::uint32_t bytesPerPixel(ColorFormat f) { return f == ColorFormat::Float32 ? 16 : 4; }

std::vector<std::uint32_t> supportedSampleCounts(const GpuContext &c) {
  const VkSampleCountFlags flags = c.properties.limits.framebufferColorSampleCounts &
                                   c.properties.limits.framebufferDepthSampleCounts;
  std::vector<std::uint32_t> counts;
  for (std::uint32_t n = 1; n <= 64; n *= 2)
    if (flags & n) counts.push_back(n);
  return counts;
}

Result<void> checkSampleCount(const GpuContext &c, std::uint32_t samples) {
  const std::vector<std::uint32_t> counts = supportedSampleCounts(c);
  if (std::find(counts.begin(), counts.end(), samples) != counts.end()) return {};
  std::string list;
  for (std::uint32_t n : counts) list += (list.empty() ? "" : ", ") + std::to_string(n);
  return Error{fmt::format("{} samples per pixel are not supported by {} (supported: {})", samples,
                           c.chosen.name, list)};
}

OffscreenTarget createOffscreenTarget(const GpuContext &c, VkExtent2D extent, ColorFormat format,
                                      std::uint32_t samples) {
  OffscreenTarget t;
  t.format = format;
  t.extent = extent;
  t.samples = VkSampleCountFlagBits(samples);
  t.color = createImage2D(c, toVkFormat(format), extent,
                          VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
  if (samples > 1)
    t.msaaColor =
        createImage2D(c, toVkFormat(format), extent,
                      VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSIENT_ATTACHMENT_BIT,
                      1, t.samples);
  t.depth = createImage2D(c, kDepthFormat, extent, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, 1,
                          t.samples);
  t.readback = createBuffer(c, VkDeviceSize(extent.width) * extent.height * bytesPerPixel(format),
                            VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUse::HostVisible);
  return t;
}

void destroyOffscreenTarget(const GpuContext &c, OffscreenTarget &t) {
  destroyBuffer(c, t.readback);
  destroyImage(c, t.depth);
  destroyImage(c, t.msaaColor);
  destroyImage(c, t.color);
  t = OffscreenTarget{};
}

void recordReadback(VkCommandBuffer cmd, const OffscreenTarget &t) {
  transitionImage(
      cmd, t.color, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
      VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
      VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
  const VkBufferImageCopy region{
      .imageSubresource = {.aspectMask = VK_IMAGE_ASPECT_COLOR_BIT, .layerCount = 1},
      .imageExtent = {t.extent.width, t.extent.height, 1}};
  vkCmdCopyImageToBuffer(cmd, t.color.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                         t.readback.buffer, 1, &region);
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
}

std::vector<std::uint8_t> readbackBytes(const OffscreenTarget &t) {
  const auto *p = static_cast<const std::uint8_t *>(t.readback.mapped);
  return std::vector<std::uint8_t>(p, p + t.readback.size);
}

ImageF readbackImage(const OffscreenTarget &t) {
  ImageF img = makeImage(t.extent.width, t.extent.height);
  if (t.format == ColorFormat::Float32) {
    std::memcpy(img.pixels.data(), t.readback.mapped, img.pixels.size() * sizeof(glm::vec4));
    return img;
  }
  const auto *p = static_cast<const std::uint8_t *>(t.readback.mapped);
  for (std::size_t i = 0; i < img.pixels.size(); ++i) {
    glm::vec4 v = glm::vec4(p[4 * i], p[4 * i + 1], p[4 * i + 2], p[4 * i + 3]) / 255.0f;
    if (t.format == ColorFormat::Srgb8)
      v = glm::vec4(srgbToLinear(v.r), srgbToLinear(v.g), srgbToLinear(v.b), v.a);
    img.pixels[i] = v;
  }
  return img;
}

} // namespace sl
