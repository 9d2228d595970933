#pragma once
// An offscreen render target: one colour image (RGBA32F for exact values, RGBA8 sRGB or RGBA8
// UNORM for 8-bit output), a D32 depth image, and a host-visible buffer the colour is copied into
// for readback. With MSAA (samples > 1) the draws go to a multisampled colour and depth image and
// are resolved (averaged) into `color` at the end of rendering.
#include <cstdint>
#include <vector>

#include <vulkan/vulkan.h>

#include "gpu/buffer.h"
#include "gpu/context.h"
#include "gpu/image.h"
#include "core/result.h"
#include "core/float_image.h"

namespace sl {

enum class ColorFormat {
  Float32, // VK_FORMAT_R32G32B32A32_SFLOAT: linear values, unclamped (EXR output, tests)
  Srgb8,   // VK_FORMAT_R8G8B8A8_SRGB: clamped, sRGB-encoded by the hardware on store
  Unorm8,  // VK_FORMAT_R8G8B8A8_UNORM: clamped, linear
};
VkFormat toVkFormat(ColorFormat f);
std::uint32_t bytesPerPixel(ColorFormat f);

inline constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;

struct OffscreenTarget {
  ColorFormat format = ColorFormat::Float32;
  VkExtent2D extent{};
  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
  Image color;     // single-sample: what is read back
  Image msaaColor; // multisampled draw target, only when samples > 1
  Image depth;     // at `samples`
  Buffer readback; // host-visible, width × height × bytesPerPixel
};

OffscreenTarget createOffscreenTarget(const GpuContext &c, VkExtent2D extent, ColorFormat format,
                                      std::uint32_t samples = 1);

// The sample counts the device supports for colour and depth targets, e.g. {1, 4} on lavapipe.
std::vector<std::uint32_t> supportedSampleCounts(const GpuContext &c);
// Fails with a message listing the supported counts.
Result<void> checkSampleCount(const GpuContext &c, std::uint32_t samples);
void destroyOffscreenTarget(const GpuContext &c, OffscreenTarget &t);

// Records the copy of the colour image (in COLOR_ATTACHMENT_OPTIMAL after rendering) into the
// readback buffer, with the barriers that make it visible to the host once the submission
// completes.
void recordReadback(VkCommandBuffer cmd, const OffscreenTarget &t);

// After the recorded readback completed: the raw texels (rows top to bottom, tightly packed).
std::vector<std::uint8_t> readbackBytes(const OffscreenTarget &t);
// ... or as linear float RGBA (8-bit sRGB texels are decoded to linear).
ImageF readbackImage(const OffscreenTarget &t);

} // namespace sl
