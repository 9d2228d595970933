#include "core/srgb.h"

#include <algorithm>
#include <cmath>

namespace sl {

float linearToSrgb(float v) {
  v = std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 1.0f);
  return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

float srgbToLinear(float s) {
  return s <= 0.04045f ? s / 12.92f : std::pow((s + 0.055f) / 1.055f, 2.4f);
}

} // namespace sl
