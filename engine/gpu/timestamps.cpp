#include "gpu/timestamps.h"

#include "gpu/vk_check.h"

namespace sl {

TimestampPool createTimestampPool(const GpuContext &c, std::uint32_t pairs) {
  TimestampPool p;
  p.pairs = pairs;
  const VkQueryPoolCreateInfo info{.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO,
                                   .queryType = VK_QUERY_TYPE_TIMESTAMP,
                                   .queryCount = 2 * pairs};
  VK_CHECK(vkCreateQueryPool(c.device, &info, nullptr, &p.pool));
  return p;
}

void destroyTimestampPool(const GpuContext &c, TimestampPool &p) {
  if (p.pool) vkDestroyQueryPool(c.device, p.pool, nullptr);
  p = TimestampPool{};
}

void beginTimestamp(VkCommandBuffer cmd, const TimestampPool &p, std::uint32_t pair) {
  vkCmdResetQueryPool(cmd, p.pool, 2 * pair, 2);
  vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT, p.pool, 2 * pair);
}

void endTimestamp(VkCommandBuffer cmd, const TimestampPool &p, std::uint32_t pair) {
  vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_BOTTOM_OF_PIPE_BIT, p.pool, 2 * pair + 1);
}

double readTimestampMs(const GpuContext &c, const TimestampPool &p, std::uint32_t pair) {
  std::uint64_t ticks[2] = {};
  VK_CHECK(vkGetQueryPoolResults(c.device, p.pool, 2 * pair, 2, sizeof(ticks), ticks,
                                 sizeof(std::uint64_t),
                                 VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  return double(ticks[1] - ticks[0]) * timestampPeriodMs(c);
}

namespace {
constexpr VkQueryPipelineStatisticFlags kStatistics =
    VK_QUERY_PIPELINE_STATISTIC_VERTEX_SHADER_INVOCATIONS_BIT |
    VK_QUERY_PIPELINE_STATISTIC_CLIPPING_PRIMITIVES_BIT |
    VK_QUERY_PIPELINE_STATISTIC_FRAGMENT_SHADER_INVOCATIONS_BIT |
    VK_QUERY_PIPELINE_STATISTIC_COMPUTE_SHADER_INVOCATIONS_BIT;
} // namespace

StatisticsQuery createStatisticsQuery(const GpuContext &c) {
  StatisticsQuery q;
  if (!c.hasPipelineStatistics) return q;
  const VkQueryPoolCreateInfo info{.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO,
                                   .queryType = VK_QUERY_TYPE_PIPELINE_STATISTICS,
                                   .queryCount = 1,
                                   .pipelineStatistics = kStatistics};
  VK_CHECK(vkCreateQueryPool(c.device, &info, nullptr, &q.pool));
  return q;
}

void destroyStatisticsQuery(const GpuContext &c, StatisticsQuery &q) {
  if (q.pool) vkDestroyQueryPool(c.device, q.pool, nullptr);
  q = StatisticsQuery{};
}

void beginStatistics(VkCommandBuffer cmd, const StatisticsQuery &q) {
  if (!q.pool) return;
  vkCmdResetQueryPool(cmd, q.pool, 0, 1);
  vkCmdBeginQuery(cmd, q.pool, 0, 0);
}

void endStatistics(VkCommandBuffer cmd, const StatisticsQuery &q) {
  if (q.pool) vkCmdEndQuery(cmd, q.pool, 0);
}

std::optional<PipelineStats> readStatistics(const GpuContext &c, const StatisticsQuery &q) {
  if (!q.pool) return std::nullopt;
  // Results come in the order of the flag bits: vertex, clipping primitives, fragment, compute.
  std::uint64_t v[4] = {};
  VK_CHECK(vkGetQueryPoolResults(c.device, q.pool, 0, 1, sizeof(v), v, sizeof(v),
                                 VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  return PipelineStats{v[0], v[1], v[2], v[3]};
}

} // namespace sl
