#pragma once
// Reads a scene file (JSON with comments; docs/scene-format.md). Every problem is an Error whose
// message is one line: "FILE: FIELD.PATH: problem", e.g.
//   scenes/a.json: lights[2].attenuation: a + b + c must be > 0
// Unknown fields are errors (a typo must not pass silently).
#include <filesystem>
#include <string_view>

#include "core/result.h"
#include "scene/scene.h"

namespace sl {

Result<Scene> loadSceneFile(const std::filesystem::path &path);

// Parses scene text; `source` names it in messages (and becomes Scene::source).
Result<Scene> parseScene(std::string_view text, const std::filesystem::path &source);

} // namespace sl
