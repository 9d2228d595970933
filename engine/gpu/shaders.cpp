#include "gpu/shaders.h"

#include <cstdlib>
#include <fstream>

#include <dlfcn.h>

#include <fmt/format.h>

#include "gpu/vk_check.h"

namespace sl {

std::filesystem::path executableDirectory() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::current_path() : exe.parent_path();
}

std::filesystem::path codeDirectory() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void *>(&codeDirectory), &info) == 0 || !info.dli_fname ||
      !*info.dli_fname)
    return executableDirectory();
  std::error_code ec;
  const std::filesystem::path file = std::filesystem::canonical(info.dli_fname, ec);
  return ec ? executableDirectory() : file.parent_path();
}

Result<std::filesystem::path> findShaderDirectory() {
  std::vector<std::filesystem::path> candidates;
  if (const char *env = std::getenv("SHADELAB_SHADER_DIR")) candidates.emplace_back(env);
  // A shared object that holds the engine (the Python module) carries its SPIR-V beside it, and
  // looks there first: the executable is then the Python interpreter.
  const std::filesystem::path exeDir = executableDirectory(), codeDir = codeDirectory();
  if (codeDir != exeDir) candidates.push_back(codeDir / "shaders");
  candidates.push_back(exeDir / "shaders");
  candidates.push_back(exeDir / ".." / "share" / "shadelab" / "shaders");
  for (const auto &dir : candidates)
    if (std::filesystem::exists(dir / "phong.frag.spv")) return dir;
  return Error{fmt::format(
      "cannot find the compiled shaders (looked in {}/shaders; set SHADELAB_SHADER_DIR)",
      codeDir.string())};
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
