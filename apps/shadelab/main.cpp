// shadelab: one executable, one subcommand per job (render, info, reference, compare, check,
// bench).
#include <cstdio>
#include <map>

#include "apps/shadelab/commands.h"
#include "core/log.h"
#include "io/scene_loader.h"

#include <fmt/format.h>

namespace sl::app {

void addDeviceOptions(CLI::App &cmd, DeviceOptions &o) {
  cmd.add_option("--device", o.device,
                 "Vulkan device: index or part of the name (see `shadelab info`); default: "
                 "$SHADELAB_DEVICE, else discrete > integrated > CPU");
  cmd.add_flag("--validation", o.validation,
               "enable VK_LAYER_KHRONOS_validation (also SHADELAB_VALIDATION=1)");
}

Result<void> applySize(const std::string &text, Output &output) {
  if (text.empty()) return {};
  unsigned w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%u%c%u%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X'))
    return Error{fmt::format("--size: expected WIDTHxHEIGHT, got '{}'", text)};
  if (w < 1 || h < 1 || w > kMaxImageExtent || h > kMaxImageExtent)
    return Error{
        fmt::format("--size: {}x{} is outside 1..{} in each dimension", w, h, kMaxImageExtent)};
  output.width = w;
  output.height = h;
  return {};
}

int fail(const std::string &message) {
  std::fprintf(stderr, "shadelab: error: %s\n", message.c_str());
  return 1;
}

} // namespace sl::app

int main(int argc, char **argv) {
  CLI::App app{
      "shadelab: classic lighting, materials and shading (flat, Gouraud, Phong) on Vulkan"};
  app.require_subcommand(1);
  app.fallthrough(); // subcommands inherit it: `shadelab render ... -v` works too
  app.set_version_flag("--version", "shadelab 0.1.0");
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "print what happens (device, pipelines, timings)");
  app.failure_message([](const CLI::App *, const CLI::Error &e) {
    return std::string("shadelab: error: ") + e.what() + " (see --help)\n";
  });
  std::map<CLI::App *, sl::app::Command> commands;
  auto add = [&](sl::app::Command (*f)(CLI::App &)) {
    const std::size_t before = app.get_subcommands({}).size();
    sl::app::Command run = f(app);
    commands[app.get_subcommands({})[before]] = run;
  };
  add(sl::app::addRenderCommand);
  add(sl::app::addInfoCommand);
  add(sl::app::addReferenceCommand);
  add(sl::app::addCompareCommand);
  add(sl::app::addCheckCommand);
  add(sl::app::addBenchCommand);
  add(sl::app::addViewCommand);
  add(sl::app::addBatchCommand);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError &e) {
    return app.exit(e);
  }
  if (verbose) sl::log::setLevel(sl::log::Level::Info);
  for (auto &[sub, run] : commands)
    if (sub->parsed()) return run();
  return 1;
}
