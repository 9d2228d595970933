#pragma once
// Messages about a job file in the scene loader's form (docs/scene-format.md#errors), one line:
//   FILE: FIELD.PATH: problem
// (fileError, io/json_reader.h; spellingHint, core/text.h), and the bridge that lets the scene
// loader check the parts of a job that use the scene file's schema (lights, camera, materials),
// with its messages re-based onto the job file.
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "core/result.h"
#include "core/text.h"
#include "io/json_reader.h"
#include "io/load_options.h"
#include "io/scene_overrides.h"
#include "scene/scene.h"

namespace sl {

// Where a top-level field of scene JSON came from in a job file: "lights" -> "jobs[1].lights".
struct FieldOrigin {
  std::string_view key;
  std::string path;
};

// The command line's -D overrides that a fragment has had applied (after the job's own), and
// the scene file they were applied to.
struct FragmentOverrides {
  std::span<const SceneOverride> overrides;
  std::filesystem::path scene;
};

// Parses scene JSON `text` with the scene loader, so that the parts of a job that use the scene
// file's schema are checked exactly like a scene file. A message about a field under one of
// `origins` (e.g. "lights[0].attenuation") is re-based onto its origin in `file`
// (e.g. "jobs.json: jobs[1].lights[0].attenuation: ..."); any other names `file` alone. A message
// about a field a -D override set names the override and the scene file instead, as `render`
// would ("-D camera.fov_y: scene.json: camera.fov_y: ..."); with -D given, the others are
// prefixed "with -D A, -D B: " (blameOverrides). `load.overrides` must be empty.
Result<Scene> parseSceneFragment(const std::string &text, const std::filesystem::path &file,
                                 std::span<const FieldOrigin> origins, const LoadOptions &load = {},
                                 const FragmentOverrides &defines = {});

} // namespace sl
