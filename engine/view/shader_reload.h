#pragma once
// Shader hot reload for the viewer (docs/viewer.md): watches a shader source folder (the layout of
// shaders/: NAME.vert|frag|comp beside include/) and, when a shader or a header it includes
// changes, recompiles the shaders affected with the glslang library (view/shader_compiler.h, the
// build's rules) and swaps them into the renderer. Only the shaders the renderer loaded
// (Renderer::shaders, by file name) are watched; a name with no source file in the folder is
// watched for appearing.
//
// All or nothing: when every affected shader compiles, the device is idled, the modules are
// replaced and every pipeline is destroyed (the renderer recreates variants on first use); when
// one fails, nothing changes and the error is reported. Changed shaders stay pending until a
// reload succeeds, so fixing one of two broken files reloads both.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/result.h"
#include "view/shader_compiler.h"
#include "render/renderer.h"

namespace sl {

// How often the files are looked at (their modification time and size) in pollShaderWatch.
inline constexpr std::chrono::milliseconds kShaderPollInterval{300};

// A file's state when last looked at; a missing file is a state too.
struct FileStamp {
  bool exists = false;
  std::filesystem::file_time_type modified{};
  std::uintmax_t size = 0;
  bool operator==(const FileStamp &) const = default;
};

struct ShaderWatch {
  std::filesystem::path sourceDir;                // NAME.vert, ... (absolute)
  std::vector<std::filesystem::path> includeDirs; // sourceDir/include, as the build's -I
  ShaderCompiler compiler;
  // Per watched shader (file name): the files it included when last compiled here; nullopt
  // until then, when it is taken to depend on every file under the include folders.
  std::map<std::string, std::optional<std::vector<std::filesystem::path>>> dependencies;
  std::map<std::filesystem::path, FileStamp> stamps; // every file looked at
  std::set<std::string> pending;                     // changed since the last successful reload
  std::chrono::steady_clock::time_point nextPoll{};
  std::uint32_t attempts = 0; // compiles tried (successful or not)
  std::uint32_t reloads = 0;  // successful swaps
};

// What one poll did.
struct ReloadOutcome {
  enum class Kind { Nothing, Reloaded, Failed } kind = Kind::Nothing;
  std::uint32_t shaders = 0; // compiled (Reloaded) or tried (Failed)
  double milliseconds = 0;   // compile + module swap (pipelines are recreated on next use)
  std::string errors;        // Failed: one "FILE:LINE: error: MESSAGE" per line
};

// Fails when sourceDir is not a folder. Takes the files' current state as the starting point.
Result<ShaderWatch> createShaderWatch(const std::filesystem::path &sourceDir,
                                      const Renderer &renderer);
void destroyShaderWatch(ShaderWatch &watch);

// Looks at the files when the poll interval has passed (or when `force`), and reloads what
// changed. Call between frames: a reload waits for the device.
ReloadOutcome pollShaderWatch(ShaderWatch &watch, Renderer &renderer, bool force = false);

// Replaces the named modules of Renderer::shaders with new ones made from `spirv` and destroys
// every pipeline variant (graphicsPipelines, flatComputePipelines), after vkDeviceWaitIdle.
void replaceShaders(Renderer &renderer,
                    const std::map<std::string, std::vector<std::uint32_t>> &spirv);

} // namespace sl
