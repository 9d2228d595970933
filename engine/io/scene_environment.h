#pragma once
// The scene file's "environment" (docs/scene-format.md#environment): the procedural sky, an
// equirectangular image, or six cube faces. Internal to the scene loader.
#include "io/json_reader.h"
#include "io/scene_values.h"

namespace sl {

// The environment; an image environment's pixels are appended to in.scene->images.
Environment readEnvironment(const JsonNode &n, SceneLoading &in);

} // namespace sl
