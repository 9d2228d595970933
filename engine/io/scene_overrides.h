#pragma once
// `-D PATH=VALUE`: a change to a scene file made on the command line (docs/scene-format.md
// "Overrides"). PATH names one value of the file's JSON in the loader's own path syntax (field
// names joined by `.`, array elements `[n]`, other keys `["as a JSON string"]`: a path copied
// from an error message works); VALUE is JSON and replaces what is there. The overrides are
// applied to the document before the scene loader reads it (parseScene, LoadOptions::overrides),
// so the result is checked exactly as a file is, with the same messages.
//
// Messages are one line and start with the override: syntax errors with the column (1-based, in
// the text after -D),
//   -D lights[1.diffuse=[1,0,0]: column 9: expected ']' after the index
// and problems with the file it is applied to with the file and the path,
//   -D lights[7].diffuse: scenes/a.json: lights[7]: the scene has 3 lights (lights[0] … lights[2]);
//   -D does not append -D output.samples: scenes/a.json: output.samples: must be ≤ 64, got 100
#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/result.h"

namespace sl {

// One step of a path: a key of an object, or an element of an array.
struct OverrideStep {
  std::string key;                  // when !index
  std::optional<std::size_t> index; // [n]
};

struct SceneOverride {
  std::string text;     // as given after -D: "lights[1].diffuse=[1,0,0]"
  std::string pathText; // its PATH as given, which names it in messages: "lights[1].diffuse"
  std::string path;     // the same path as the loader spells paths (io/json_reader.h keyPath)
  std::vector<OverrideStep> steps; // at least one
  nlohmann::ordered_json value;
};

// Parses "PATH=VALUE". Fails with "-D TEXT: column N: problem" for a path that breaks the grammar
// and "-D TEXT: value: problem" for a VALUE that is not JSON (the JSON parser's words, its
// column counted in VALUE).
Result<SceneOverride> parseOverride(std::string_view text);
Result<std::vector<SceneOverride>> parseOverrides(std::span<const std::string> texts);

// Applies `overrides` to the scene document `scene` (a JSON object) in order, each replacing the
// value at its path. Every step of a path must exist except the last, which may name a field the
// object lacks (it is added), and except a top-level section the file leaves out (`output`,
// `camera`, ...: it is added as an empty object); an array element must exist (no append). On
// failure `scene` may be partly changed and the message names the override, `source` and the
// path of the step that failed.
Result<void> applyOverrides(nlohmann::ordered_json &scene, std::span<const SceneOverride> overrides,
                            const std::filesystem::path &source);

// The override that a loader problem "PATH: problem" (a message after its "FILE: ") is about:
// the last one whose path is PATH, lies beneath it or above it; null when none is.
const SceneOverride *overrideBehind(std::span<const SceneOverride> overrides,
                                    std::string_view pathAndProblem);

// The override among `texts` that set `field` of the scene ("output.samples"), as messages name
// it: "-D output.samples"; "" when none did. For checks made after loading (the device's sample
// count), so that they name the -D as the loader's messages do.
std::string overrideSetting(std::span<const std::string> texts, std::string_view field);

// A loader error about the document of `source` with `overrides` applied, prefixed so that the
// user sees where it came from: "-D PATH: " for the override it is about (overrideBehind), else
// "with -D A, -D B: ".
Error blameOverrides(const Error &error, std::span<const SceneOverride> overrides,
                     const std::filesystem::path &source);

// The error for overrides given with a glTF model instead of a scene file.
Error overridesNeedASceneFile(const std::filesystem::path &model);

} // namespace sl
