#pragma once
// SPIR-V files are built into bin/shaders beside the executables (cmake/CompileShaders.cmake) and
// found relative to the running executable, never the working directory. Search order:
// $SHADELAB_SHADER_DIR; <dir>/shaders of the shared object the engine is linked into, when that is
// not the executable (the Python module, python/); <exe dir>/shaders;
// <exe dir>/../share/shadelab/shaders.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "core/result.h"
#include "gpu/context.h"

namespace sl {

std::filesystem::path executableDirectory();
// The folder of the file that holds this code: the executable, or the shared object the engine
// was linked into (dladdr); executableDirectory() when that cannot be told.
std::filesystem::path codeDirectory();
Result<std::filesystem::path> findShaderDirectory();
Result<std::vector<std::uint32_t>> loadSpirv(const std::filesystem::path &file);

VkShaderModule createShaderModule(const GpuContext &c, const std::vector<std::uint32_t> &code);

} // namespace sl
