#pragma once
// SPIR-V files are built into bin/shaders beside the executables (cmake/CompileShaders.cmake),
// installed into share/shadelab/shaders (cmake/Install.cmake), and found relative to the running
// code, never the working directory (core/install_layout.h). Search order: $SHADELAB_SHADER_DIR;
// <dir>/shaders of the shared object the engine is linked into, when that is not the executable
// (the Python module, python/); <exe dir>/shaders; <exe dir>/../share/shadelab/shaders.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "core/result.h"
#include "gpu/context.h"

namespace sl {

Result<std::filesystem::path> findShaderDirectory();
Result<std::vector<std::uint32_t>> loadSpirv(const std::filesystem::path &file);

VkShaderModule createShaderModule(const GpuContext &c, const std::vector<std::uint32_t> &code);

} // namespace sl
