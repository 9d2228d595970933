#pragma once
// GPU timing: a pool of timestamp pairs (begin/end of a frame or a pass), and, where the device has
// them, pipeline statistics (vertex and fragment shader invocations, clipping primitives).
#include <cstdint>
#include <optional>

#include <vulkan/vulkan.h>

#include "gpu/context.h"

namespace sl {

struct TimestampPool {
  VkQueryPool pool = VK_NULL_HANDLE;
  std::uint32_t pairs = 0;
};

TimestampPool createTimestampPool(const GpuContext &c, std::uint32_t pairs);
void destroyTimestampPool(const GpuContext &c, TimestampPool &p);
// Resets pair i and writes its begin timestamp; call at the start of the commands it measures.
void beginTimestamp(VkCommandBuffer cmd, const TimestampPool &p, std::uint32_t pair);
void endTimestamp(VkCommandBuffer cmd, const TimestampPool &p, std::uint32_t pair);
// Milliseconds between begin and end of pair i, once the commands have completed.
double readTimestampMs(const GpuContext &c, const TimestampPool &p, std::uint32_t pair);

struct PipelineStats {
  std::uint64_t vertexInvocations = 0;
  std::uint64_t clippingPrimitives = 0; // primitives that reached rasterisation
  std::uint64_t fragmentInvocations = 0;
  std::uint64_t computeInvocations = 0;
};

struct StatisticsQuery {
  VkQueryPool pool = VK_NULL_HANDLE; // VK_NULL_HANDLE where the device has no statistics queries
};

StatisticsQuery createStatisticsQuery(const GpuContext &c);
void destroyStatisticsQuery(const GpuContext &c, StatisticsQuery &q);
void beginStatistics(VkCommandBuffer cmd, const StatisticsQuery &q); // outside a render pass
void endStatistics(VkCommandBuffer cmd, const StatisticsQuery &q);
std::optional<PipelineStats> readStatistics(const GpuContext &c, const StatisticsQuery &q);

} // namespace sl
