#pragma once
// GLSL -> SPIR-V at run time with the glslang library (the viewer's shader hot reload), by the
// same rules as the build's glslangValidator (cmake/CompileShaders.cmake): `-V --target-env
// vulkan1.3` (Vulkan rules, SPIR-V 1.6, no debug info, no optimiser), `#include "..."` searched
// in the including file's folder, then in the folders of the files that included it, then in the
// include directories (`-I`), and the result checked by SPIRV-Tools' validator like spirv-val.
// The stage comes from the extension: .vert, .frag, .comp (also .geom, .tesc, .tese).
//
// glslang keeps process-wide tables (the built-in symbol tables, built on first use and freed
// when its reference count drops to zero): a ShaderCompiler holds one reference for as long as
// it lives, so that compiling again does not rebuild them. Not thread-safe: one thread compiles.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/result.h"

namespace sl {

struct ShaderCompiler {
  bool initialised = false;
};

ShaderCompiler createShaderCompiler();
void destroyShaderCompiler(ShaderCompiler &compiler);

struct CompiledShader {
  std::vector<std::uint32_t> spirv;
  // Every file #included, directly or not, as the includer resolved it (absolute, normalised),
  // each once: what the build's depfile lists besides the shader itself.
  std::vector<std::filesystem::path> includes;
};

// On failure the error's message has one line per problem, each "FILE:LINE: error: MESSAGE"
// (FILE the shader or the header where it is, as given or resolved), or "FILE: error: MESSAGE"
// for problems without a line (a missing file, linking, SPIR-V validation).
Result<CompiledShader> compileShader(const ShaderCompiler &compiler,
                                     const std::filesystem::path &file,
                                     const std::vector<std::filesystem::path> &includeDirs);

} // namespace sl
