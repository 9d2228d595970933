#pragma once
// The scene file's "objects" (docs/scene-format.md#objects): a procedural mesh with its material
// and transform, or a glTF file placed as a whole (gltf_scene.h). Internal to the scene loader.
#include "io/json_reader.h"
#include "io/scene_values.h"

namespace sl {

// Appends the object (or the glTF file's objects) to in.scene; materials by name from `index`.
void readObject(const JsonNode &n, SceneLoading &in, MaterialIndex &index);

} // namespace sl
