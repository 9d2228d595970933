#include "gpu/pipeline_cache.h"

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <vector>

#include <fmt/format.h>
#include <unistd.h>

#include "core/log.h"
#include "gpu/vk_check.h"

namespace sl {

namespace fs = std::filesystem;

fs::path defaultPipelineCachePath(const GpuContext &c) {
  fs::path dir;
  if (const char *xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    dir = fs::path(xdg) / "shadelab";
  else if (const char *home = std::getenv("HOME"); home && *home)
    dir = fs::path(home) / ".cache" / "shadelab";
  else
    return {};
  std::string uuid;
  for (std::uint8_t b : c.properties.pipelineCacheUUID) uuid += fmt::format("{:02x}", b);
  return dir / fmt::format("pipelines-{:04x}-{:04x}-{}.bin", c.properties.vendorID,
                           c.properties.deviceID, uuid);
}

namespace {

// The header every pipeline cache starts with (VkPipelineCacheHeaderVersionOne).
bool matchesDevice(const GpuContext &c, const std::vector<char> &data) {
  VkPipelineCacheHeaderVersionOne header;
  if (data.size() < sizeof header) return false;
  std::memcpy(&header, data.data(), sizeof header);
  return header.headerSize >= sizeof header &&
         header.headerVersion == VK_PIPELINE_CACHE_HEADER_VERSION_ONE &&
         header.vendorID == c.properties.vendorID && header.deviceID == c.properties.deviceID &&
         std::memcmp(header.pipelineCacheUUID, c.properties.pipelineCacheUUID, VK_UUID_SIZE) == 0;
}

} // namespace

PipelineCache createPipelineCache(const GpuContext &c) {
  PipelineCache pc;
  const char *env = std::getenv("SHADELAB_PIPELINE_CACHE");
  if (env && (std::strcmp(env, "off") == 0 || std::strcmp(env, "0") == 0))
    pc.file.clear();
  else
    pc.file = env && *env ? fs::path(env) : defaultPipelineCachePath(c);

  std::vector<char> data;
  if (!pc.file.empty()) {
    std::ifstream in(pc.file, std::ios::binary);
    if (in) data.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (!data.empty() && !matchesDevice(c, data)) {
      log::info("pipeline cache {}: made for another device or driver; starting empty",
                pc.file.string());
      data.clear();
    }
  }
  pc.loaded = !data.empty();
  const VkPipelineCacheCreateInfo info{.sType = VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO,
                                       .initialDataSize = data.size(),
                                       .pInitialData = data.empty() ? nullptr : data.data()};
  VK_CHECK(vkCreatePipelineCache(c.device, &info, nullptr, &pc.cache));
  return pc;
}

void destroyPipelineCache(const GpuContext &c, PipelineCache &pc) {
  if (!pc.cache) return;
  if (!pc.file.empty()) {
    std::size_t size = 0;
    VK_CHECK(vkGetPipelineCacheData(c.device, pc.cache, &size, nullptr));
    std::vector<char> data(size);
    VK_CHECK(vkGetPipelineCacheData(c.device, pc.cache, &size, data.data()));
    std::error_code ec;
    fs::create_directories(pc.file.parent_path(), ec);
    const fs::path tmp = pc.file.string() + fmt::format(".tmp-{}", ::getpid());
    {
      std::ofstream out(tmp, std::ios::binary);
      out.write(data.data(), std::streamsize(size));
      if (!out) ec = std::make_error_code(std::errc::io_error);
    }
    if (!ec) fs::rename(tmp, pc.file, ec);
    if (ec) {
      fs::remove(tmp, ec);
      log::info("pipeline cache {}: not saved", pc.file.string());
    }
  }
  vkDestroyPipelineCache(c.device, pc.cache, nullptr);
  pc = PipelineCache{};
}

} // namespace sl
