#include "view/shader_reload.h"

#include <algorithm>
#include <system_error>

#include <fmt/format.h>

#include "gpu/shaders.h"

namespace sl {

// The files are polled (stat every few hundred milliseconds) rather than watched with inotify:
// it is portable (inotify is Linux-only; editors that save by writing a new file and renaming it
// over the old one need extra care there), needs no thread or file descriptor, and a few dozen
// stats per poll cost nothing next to a frame.

namespace {

namespace fs = std::filesystem;

FileStamp stampOf(const fs::path &file) {
  std::error_code ec;
  FileStamp s;
  if (!fs::is_regular_file(file, ec)) return s;
  s.modified = fs::last_write_time(file, ec);
  if (ec) return s;
  s.size = fs::file_size(file, ec);
  s.exists = !ec;
  return s;
}

// Every regular file under the include folders (headers nobody includes yet included).
std::vector<fs::path> headerFiles(const ShaderWatch &w) {
  std::vector<fs::path> files;
  for (const fs::path &dir : w.includeDirs) {
    std::error_code ec;
    for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
      if (it->is_regular_file(ec)) files.push_back(it->path().lexically_normal());
  }
  return files;
}

// The files whose stamp changed since the last look (and records the new stamps).
std::vector<fs::path> changedFiles(ShaderWatch &w) {
  std::set<fs::path> files;
  for (const auto &[name, deps] : w.dependencies) {
    files.insert(w.sourceDir / name);
    if (deps) files.insert(deps->begin(), deps->end());
  }
  for (const fs::path &h : headerFiles(w)) files.insert(h);
  for (const auto &[file, stamp] : w.stamps) files.insert(file); // deleted ones too
  std::vector<fs::path> changed;
  for (const fs::path &file : files) {
    const FileStamp now = stampOf(file);
    auto [it, inserted] = w.stamps.try_emplace(file, now);
    if (inserted ? now.exists : it->second != now) changed.push_back(file);
    it->second = now;
  }
  return changed;
}

bool dependsOn(const ShaderWatch &w, const std::string &name, const fs::path &file) {
  if (file == w.sourceDir / name) return true;
  const auto &deps = w.dependencies.at(name);
  if (deps) return std::find(deps->begin(), deps->end(), file) != deps->end();
  // Not compiled here yet: every file but the other shaders may be one of its headers.
  return !w.dependencies.count(file.filename().string()) || file.parent_path() != w.sourceDir;
}

} // namespace

Result<ShaderWatch> createShaderWatch(const fs::path &sourceDir, const Renderer &renderer) {
  std::error_code ec;
  const fs::path dir = fs::absolute(sourceDir, ec).lexically_normal();
  if (ec || !fs::is_directory(dir, ec))
    return Error{fmt::format("{}: not a shader source folder", sourceDir.string())};
  ShaderWatch w;
  w.sourceDir = dir;
  w.includeDirs = {dir / "include"};
  for (const auto &[name, module] : renderer.shaders) w.dependencies[name] = std::nullopt;
  changedFiles(w); // the starting state
  w.compiler = createShaderCompiler();
  w.nextPoll = std::chrono::steady_clock::now() + kShaderPollInterval;
  return w;
}

void destroyShaderWatch(ShaderWatch &w) {
  destroyShaderCompiler(w.compiler);
  w = ShaderWatch{};
}

void replaceShaders(Renderer &r, const std::map<std::string, std::vector<std::uint32_t>> &spirv) {
  const GpuContext &c = *r.context;
  std::map<std::string, VkShaderModule> modules;
  for (const auto &[name, code] : spirv) modules[name] = createShaderModule(c, code);
  vkDeviceWaitIdle(c.device); // the last frame may still use the old pipelines
  for (auto &[key, p] : r.graphicsPipelines) vkDestroyPipeline(c.device, p, nullptr);
  for (auto &[key, p] : r.flatComputePipelines) vkDestroyPipeline(c.device, p, nullptr);
  r.graphicsPipelines.clear();
  r.flatComputePipelines.clear();
  for (auto &[name, module] : modules) {
    if (auto it = r.shaders.find(name); it != r.shaders.end())
      vkDestroyShaderModule(c.device, it->second, nullptr);
    r.shaders[name] = module;
  }
}

ReloadOutcome pollShaderWatch(ShaderWatch &w, Renderer &r, bool force) {
  const auto start = std::chrono::steady_clock::now();
  if (!force && start < w.nextPoll) return {};
  w.nextPoll = start + kShaderPollInterval;
  const std::vector<fs::path> changed = changedFiles(w);
  if (changed.empty()) return {};
  for (const auto &[name, deps] : w.dependencies)
    for (const fs::path &file : changed)
      if (dependsOn(w, name, file)) w.pending.insert(name);
  // A changed file no shader depends on (a new header, an unwatched file): nothing to do.
  if (w.pending.empty()) return {};

  ReloadOutcome out;
  std::map<std::string, std::vector<std::uint32_t>> spirv;
  std::map<std::string, std::vector<fs::path>> includes;
  std::vector<std::string> errors;
  for (const std::string &name : w.pending) {
    const fs::path file = w.sourceDir / name;
    if (!w.stamps[file].exists) continue; // not in this folder (yet): the loaded module stays
    Result<CompiledShader> compiled = compileShader(w.compiler, file, w.includeDirs);
    ++out.shaders;
    if (!compiled) {
      errors.push_back(compiled.error().message);
      continue;
    }
    spirv[name] = std::move(compiled->spirv);
    includes[name] = std::move(compiled->includes);
  }
  if (out.shaders == 0) { // only shaders missing from the folder changed
    w.pending.clear();
    return {};
  }
  ++w.attempts;
  if (!errors.empty()) {
    out.kind = ReloadOutcome::Kind::Failed;
    for (const std::string &e : errors) out.errors += (out.errors.empty() ? "" : "\n") + e;
  } else {
    replaceShaders(r, spirv);
    for (auto &[name, deps] : includes) {
      for (const fs::path &file : deps) w.stamps.try_emplace(file, stampOf(file));
      w.dependencies[name] = std::move(deps);
    }
    w.pending.clear();
    ++w.reloads;
    out.kind = ReloadOutcome::Kind::Reloaded;
  }
  out.milliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

} // namespace sl
