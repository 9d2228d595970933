#pragma once
// What a caller may change when a file is read. A scene file is the user's own and may refer to
// anything (`../textures/a.png`); a glTF model is untrusted input and reads only beneath its
// asset root (asset_root.h, docs/gltf.md "Files a model may read"). The command line's `-D`
// overrides change the scene file's JSON before it is read (scene_overrides.h).
#include <filesystem>
#include <string>
#include <vector>

namespace sl {

struct LoadOptions {
  // The folder every glTF model's buffers and images must lie in (--asset-root, a job file's
  // "asset_root"); empty: each model's own folder.
  std::filesystem::path assetRoot;
  // -D PATH=VALUE texts (parseOverride), applied in order to every scene file read; a glTF model
  // read instead of a scene file is then an error (overridesNeedASceneFile).
  std::vector<std::string> overrides;
};

} // namespace sl
