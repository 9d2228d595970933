#include "render/output_limits.h"

#include <fmt/format.h>

#include "gpu/offscreen_target.h"

namespace sl {

Result<void> checkOutputLimits(const GpuContext &c, const Output &output,
                               std::string_view sceneName, std::string_view samplesOrigin) {
  const std::uint32_t maxDim = c.properties.limits.maxImageDimension2D;
  if (output.width > maxDim || output.height > maxDim)
    return Error{fmt::format("{}: output {}x{} exceeds the device's maximum image size {}",
                             sceneName, output.width, output.height, maxDim)};
  if (Result<void> ok = checkSampleCount(c, output.samples); !ok)
    return Error{fmt::format("{}: {}", samplesOrigin, ok.error().message)};
  return {};
}

} // namespace sl
