#pragma once
// The scene file's "lights" (docs/scene-format.md#lights): each light's fields by its type, its
// shadow settings, and the limits on lights and shadow views. Internal to the scene loader.
#include <vector>

#include "io/json_reader.h"
#include "scene/scene.h"

namespace sl {

std::vector<Light> readLights(const JsonNode &n);

} // namespace sl
