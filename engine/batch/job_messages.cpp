#include "batch/job_messages.h"

#include <fmt/format.h>

#include "io/scene_loader.h"

namespace sl {

namespace {

// The loader names the source it was given; fragments are parsed under this name, which no real
// file has, so that its prefix can be replaced reliably.
constexpr std::string_view kFragmentSource = "<job fragment>";

// The loader's "PATH: problem" about a fragment, named by its origin in the job file `file`.
Error rebased(std::string_view rest, const std::filesystem::path &file,
              std::span<const FieldOrigin> origins) {
  for (const FieldOrigin &o : origins) {
    const std::string_view key = o.key;
    if (rest.substr(0, key.size()) == key && rest.size() > key.size() &&
        std::string_view(".[:").find(rest[key.size()]) != std::string_view::npos)
      return Error{oneLine(fmt::format("{}: {}{}", file.string(), o.path, rest.substr(key.size())),
                           {.escape = true})};
  }
  return fileError(file, "", rest);
}

} // namespace

Result<Scene> parseSceneFragment(const std::string &text, const std::filesystem::path &file,
                                 std::span<const FieldOrigin> origins, const LoadOptions &load,
                                 const FragmentOverrides &defines) {
  Result<Scene> scene = parseScene(text, std::string(kFragmentSource), load);
  if (scene) return scene;
  // "<job fragment>: lights[0].attenuation: problem" -> "FILE: ORIGIN[0].attenuation: problem"
  std::string_view rest = scene.error().message;
  const std::string prefix = fmt::format("{}: ", kFragmentSource);
  if (rest.substr(0, prefix.size()) == prefix) rest.remove_prefix(prefix.size());
  if (defines.overrides.empty()) return rebased(rest, file, origins);
  if (const SceneOverride *o = overrideBehind(defines.overrides, rest))
    return Error{oneLine(fmt::format("-D {}: {}: {}", o->pathText, defines.scene.string(), rest),
                         {.escape = true})};
  // About the job's own fields or the scene's: blameOverrides' "with -D …: " (the source it is
  // given matches no message).
  return blameOverrides(rebased(rest, file, origins), defines.overrides, {});
}

} // namespace sl
