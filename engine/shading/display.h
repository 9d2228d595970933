#pragma once
// The display transforms of shaders/include/shadelab/display.h seen from C++ (sl::display, single
// precision, the arithmetic the fragment shaders do), and the scene's choice of one for a target:
// 8-bit images and the window get linear × 2^exposure -> curve -> clamp, float images none.
#include <cmath>
#include <cstdint>

#include <glm/glm.hpp>

#include "abi/shared_types.h"
#include "core/float_image.h"
#include "scene/scene.h"

#define SL_FN inline
namespace sl::display {
using namespace sl::gpu;
using real = float;
#include "abi/glsl_prelude.h"
#include "shadelab/display.h"
} // namespace sl::display
#undef SL_FN

namespace sl {

// The factor on linear values of `stops` of exposure: 2^stops, the value GpuFrame::exposure holds.
float exposureScale(float stops);

// The kSpecDisplay value of the scene's pipelines for a target: gpu::kDisplayLinear for a float
// target or for `tonemap: none` at exposure 0 (no code compiled in, values exactly as before),
// else gpu::kDisplayNone + the curve.
std::uint32_t displayCurve(const Output &output, bool floatTarget);

// What an 8-bit target receives for linear `c` under `output`'s transform (rgb in [0, 1]); with
// kDisplayLinear, `c` itself.
glm::vec3 displayedColor(const Output &output, glm::vec3 c);

// Every pixel's rgb through displayedColor, alpha kept: a CPU-rendered image before an 8-bit
// writer (shadelab reference -o x.png).
void applyDisplayTransform(const Output &output, ImageF &image);

} // namespace sl
