#pragma once
// The device's limits on a scene's output, checked before a target is made for it: the image
// size (maxImageDimension2D) and the MSAA sample count. One check for `render`, `batch` and the
// Python module (python/), so that each says the same:
//   SCENE: output 20000x100 exceeds the device's maximum image size 16384
//   ORIGIN: 128 samples per pixel are not supported by DEVICE (supported: 1, 4)
// where ORIGIN names what set output.samples ("--samples", "a.json: output.samples",
// "-D output.samples: a.json: output.samples").
#include <string_view>

#include "core/result.h"
#include "gpu/context.h"
#include "scene/scene.h"

namespace sl {

Result<void> checkOutputLimits(const GpuContext &c, const Output &output,
                               std::string_view sceneName, std::string_view samplesOrigin);

} // namespace sl
