// shadelab info: the Vulkan devices, the one shadelab would choose, and its key limits.
#include <cstdio>

#include "apps/shadelab/commands.h"
#include "gpu/context.h"

namespace sl::app {

namespace {

std::string sampleCounts(VkSampleCountFlags flags) {
  std::string s;
  for (int n = 1; n <= 64; n *= 2)
    if (flags & VkSampleCountFlags(n)) s += (s.empty() ? "" : ", ") + std::to_string(n);
  return s;
}

int runInfo(const DeviceOptions &o) {
  Result<GpuContext> created = createContext(contextOptions(o));
  if (!created) return fail(created.error().message);
  GpuContext &c = *created;
  std::printf("Vulkan devices:\n");
  for (const DeviceDescription &d : c.devices)
    std::printf("  %c %u: %s (%s, Vulkan %u.%u.%u, %s)%s\n", d.index == c.chosen.index ? '*' : ' ',
                d.index, d.name.c_str(), toString(d.type), VK_API_VERSION_MAJOR(d.apiVersion),
                VK_API_VERSION_MINOR(d.apiVersion), VK_API_VERSION_PATCH(d.apiVersion),
                d.driver.c_str(), d.usable ? "" : " [not usable]");
  const VkPhysicalDeviceLimits &l = c.properties.limits;
  std::printf("chosen: %u: %s\n", c.chosen.index, c.chosen.name.c_str());
  std::printf("  max image size:          %u\n", l.maxImageDimension2D);
  std::printf("  max uniform buffer:      %u bytes\n", l.maxUniformBufferRange);
  std::printf("  max push constants:      %u bytes\n", l.maxPushConstantsSize);
  std::printf("  colour sample counts:    %s\n",
              sampleCounts(l.framebufferColorSampleCounts).c_str());
  std::printf("  max anisotropy:          %.0f%s\n", l.maxSamplerAnisotropy,
              c.hasAnisotropy ? "" : " (unsupported)");
  std::printf("  timestamp period:        %.3f ns\n", l.timestampPeriod);
  std::printf("  pipeline statistics:     %s\n", c.hasPipelineStatistics ? "yes" : "no");
  std::printf("  validation:              %s\n", c.validationEnabled ? "on" : "off");
  destroyContext(c);
  return 0;
}

} // namespace

Command infoCommand(CLI::App &cmd) { return defineCommand(cmd, addDeviceOptions, runInfo); }

} // namespace sl::app
