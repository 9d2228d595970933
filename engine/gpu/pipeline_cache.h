#pragma once
// A VkPipelineCache persisted on disk, so that a second run creates its pipelines from the cache.
// File: $SHADELAB_PIPELINE_CACHE if set ("off" disables persistence), else
// $XDG_CACHE_HOME/shadelab/ or ~/.cache/shadelab/, named after the device's vendor, device id and
// pipeline-cache UUID, so a driver update or another GPU never reads a foreign cache. A file whose
// header does not match is ignored (with a log line), never passed to the driver.
#include <filesystem>

#include <vulkan/vulkan.h>

#include "gpu/context.h"

namespace sl {

struct PipelineCache {
  VkPipelineCache cache = VK_NULL_HANDLE;
  std::filesystem::path file; // empty: not persisted
  bool loaded = false;        // the file existed and matched this device
};

PipelineCache createPipelineCache(const GpuContext &c);
// Writes the cache to its file (atomically) when persisted, then destroys it.
void destroyPipelineCache(const GpuContext &c, PipelineCache &cache);

std::filesystem::path defaultPipelineCachePath(const GpuContext &c);

} // namespace sl
