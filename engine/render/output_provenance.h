#pragma once
// What an output's provenance (image/provenance.h) takes from the scene and the device, so that
// render, batch, reference and the viewer's screenshots describe their images the same way.
#include <optional>
#include <string>

#include "gpu/context.h"
#include "image/provenance.h"
#include "scene/scene.h"

namespace sl {

// Size, samples, exposure, tonemap, the camera's pose, the shading method(s) drawn and the
// version, from the scene as it is rendered (after every override). `shading` replaces every
// object's method, as FrameOptions::shading does; without it each object draws its own, and the
// distinct methods are listed ("flat, phong"). The caller adds the command, the scene file, the
// overrides, where the camera came from and the device.
Provenance sceneProvenance(const Scene &scene, std::optional<ShadingMethod> shading);

// "position (0, 1, 4), target (0, 0, 0), up (0, 1, 0), fov_y 45" (orthographic: "ortho_height 2").
std::string cameraPose(const Camera &camera);

// The chosen device's name and driver.
void setDevice(Provenance &provenance, const GpuContext &context);

} // namespace sl
