#include "gpu/shaders.h"

#include <cstdlib>
#include <fstream>

#include <fmt/format.h>

#include "core/install_layout.h"
#include "gpu/vk_check.h"

namespace sl {

Result<std::filesystem::path> findShaderDirectory() {
  const std::filesystem::path built = executableDirectory() / "shaders";
  const std::filesystem::path installed = installedDataDirectory() / "shaders";
  std::vector<std::filesystem::path> candidates;
  if (const char *env = std::getenv("SHADELAB_SHADER_DIR")) candidates.emplace_back(env);
  // A shared object that holds the engine (the Python module) carries its SPIR-V beside it, and
  // looks there first: the executable is then the Python interpreter.
  const std::filesystem::path codeDir = codeDirectory();
  if (codeDir != executableDirectory()) candidates.push_back(codeDir / "shaders");
  candidates.push_back(built);
  candidates.push_back(installed);
  for (const auto &dir : candidates)
    if (std::filesystem::exists(dir / "phong.frag.spv")) return dir;
  return Error{
      fmt::format("cannot find the compiled shaders (looked in {} and {}; set SHADELAB_SHADER_DIR)",
                  built.string(), installed.string())};
}

Result<std::vector<std::uint32_t>> loadSpirv(const std::filesystem::path &file) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  if (!in) return Error{fmt::format("{}: cannot open shader", file.string())};
  const std::streamsize size = in.tellg();
  if (size <= 0 || size % 4 != 0) return Error{fmt::format("{}: not a SPIR-V file", file.string())};
  std::vector<std::uint32_t> code(std::size_t(size) / 4);
  in.seekg(0);
  in.read(reinterpret_cast<char *>(code.data()), size);
  if (!in || code[0] != 0x07230203u)
    return Error{fmt::format("{}: not a SPIR-V file", file.string())};
  return code;
}

VkShaderModule createShaderModule(const GpuContext &c, const std::vector<std::uint32_t> &code) {
  const VkShaderModuleCreateInfo info{.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO,
                                      .codeSize = code.size() * 4,
                                      .pCode = code.data()};
  VkShaderModule module;
  VK_CHECK(vkCreateShaderModule(c.device, &info, nullptr, &module));
  return module;
}

} // namespace sl
