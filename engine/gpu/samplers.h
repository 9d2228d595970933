#pragma once
// The stock samplers, created once per context and chosen by intent at bind time (after Granite):
// filter × address mode. Anisotropy is off here; textured materials that want it get their own.
#include <array>

#include <vulkan/vulkan.h>

#include "gpu/context.h"

namespace sl {

enum class StockSampler {
  NearestRepeat,
  LinearRepeat,
  NearestMirror,
  LinearMirror,
  NearestClamp, // clamp to edge
  LinearClamp,
  NearestBorder, // clamp to an opaque black border
  LinearBorder,
  Count
};
const char *toString(StockSampler s);

struct SamplerSet {
  std::array<VkSampler, std::size_t(StockSampler::Count)> samplers{};
  // Shadow maps: depth comparison (reference ≤ stored is lit), clamp to an opaque white border
  // (outside a map is lit), bilinear where the device filters D32 linearly (a 2×2 PCF per tap).
  VkSampler shadowCompare = VK_NULL_HANDLE;
  bool shadowLinear = false;
  VkSampler get(StockSampler s) const { return samplers[std::size_t(s)]; }
};

SamplerSet createSamplerSet(const GpuContext &c);
void destroySamplerSet(const GpuContext &c, SamplerSet &set);

} // namespace sl
