#pragma once
// The scene file's materials (docs/scene-format.md#materials): the "materials" section, and one
// material's fields with its texture (an image file or a procedural pattern) and mapping.
// Internal to the scene loader.
#include <string>
#include <vector>

#include "io/json_reader.h"
#include "io/scene_values.h"

namespace sl {

// The "materials" object: name → material, appended to `materials` and entered in `index`.
void readMaterials(const JsonNode &n, std::vector<Material> &materials, MaterialIndex &index,
                   SceneLoading &in);

// One material object (in "materials" or inline in an object); its images go to in.scene.
Material readMaterial(const JsonNode &n, std::string name, SceneLoading &in);

} // namespace sl
