// shadelab info: the Vulkan devices, the one shadelab would choose, and its key limits; or, given
// a FILE, how shadelab made that image (its provenance, image/provenance.h).
#include <cstdio>

#include <nlohmann/json.hpp>

#include "apps/shadelab/commands.h"
#include "gpu/context.h"
#include "image/provenance.h"

namespace sl::app {

namespace {

std::string sampleCounts(VkSampleCountFlags flags) {
  std::string s;
  for (int n = 1; n <= 64; n *= 2)
    if (flags & VkSampleCountFlags(n)) s += (s.empty() ? "" : ", ") + std::to_string(n);
  return s;
}

struct InfoOptions {
  std::string file; // empty: the devices
  bool json = false;
  DeviceOptions device;
};

// One "key: value" line per entry (--json: one object), or a line saying there are none.
int printProvenance(const InfoOptions &o) {
  Result<std::vector<ProvenanceEntry>> entries = readProvenance(o.file);
  if (!entries) return fail(entries.error().message);
  if (o.json) {
    nlohmann::ordered_json provenance;
    for (const ProvenanceEntry &e : *entries) provenance[e.key] = e.value;
    const nlohmann::ordered_json j{{"file", o.file}, {"provenance", provenance}};
    std::printf("%s\n", j.dump(2).c_str());
  } else if (entries->empty()) {
    std::printf("%s: no provenance recorded (not written by shadelab, or a format that holds "
                "none: .hdr, .pfm, .bmp)\n",
                o.file.c_str());
  } else {
    for (const ProvenanceEntry &e : *entries)
      std::printf("%s: %s\n", e.key.c_str(), e.value.c_str());
  }
  return 0;
}

int runInfo(const InfoOptions &io) {
  if (!io.file.empty()) return printProvenance(io);
  if (io.json) return failUsage("info: --json: needs a FILE (the device list is text only)");
  const DeviceOptions &o = io.device;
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

void defineInfoOptions(CLI::App &cmd, InfoOptions &o) {
  cmd.add_option("file", o.file,
                 "an image shadelab wrote: print how it was made, one 'key: value' line each "
                 "(command, job, scene, overrides, shading, camera, camera_pose, size, samples, "
                 "exposure, tonemap, device, driver, version), read from its EXR attributes, PNG "
                 "text chunks or TIFF/JPEG description (docs/scene-format.md \"Provenance\"); "
                 "without FILE: the Vulkan devices");
  cmd.add_flag("--json", o.json,
               "with FILE: one JSON object {\"file\": ..., \"provenance\": {key: value, ...} or "
               "null}");
  addDeviceOptions(cmd, o.device);
}

} // namespace

Command infoCommand(CLI::App &cmd) { return defineCommand(cmd, defineInfoOptions, runInfo); }

} // namespace sl::app
