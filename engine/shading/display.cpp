#include "shading/display.h"

namespace sl {

float exposureScale(float stops) { return std::exp2(stops); }

std::uint32_t displayCurve(const Output &output, bool floatTarget) {
  if (floatTarget || (output.tonemap == Tonemap::None && output.exposure == 0.0f))
    return gpu::kDisplayLinear;
  static_assert(gpu::kDisplayNone + std::uint32_t(Tonemap::Reinhard) == gpu::kDisplayReinhard);
  static_assert(gpu::kDisplayNone + std::uint32_t(Tonemap::Aces) == gpu::kDisplayAces);
  static_assert(gpu::kDisplayNone + std::uint32_t(Tonemap::Neutral) == gpu::kDisplayNeutral);
  return gpu::kDisplayNone + std::uint32_t(output.tonemap);
}

glm::vec3 displayedColor(const Output &output, glm::vec3 c) {
  const std::uint32_t curve = displayCurve(output, false);
  if (curve == gpu::kDisplayLinear) return c;
  return display::displayTransform(c, glm::vec3(exposureScale(output.exposure)), curve);
}

void applyDisplayTransform(const Output &output, ImageF &image) {
  if (displayCurve(output, false) == gpu::kDisplayLinear) return;
  for (glm::vec4 &p : image.pixels) p = glm::vec4(displayedColor(output, glm::vec3(p)), p.w);
}

} // namespace sl
