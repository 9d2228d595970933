#pragma once
// The subcommands of the shadelab executable. Each registers its options on the CLI11 app and
// returns a function that runs it, giving the process exit status. The apps are thin: they parse
// arguments and call the engine.
#include <functional>
#include <string>

#include <CLI/CLI.hpp>

#include "core/result.h"
#include "scene/scene.h"

namespace sl::app {

using Command = std::function<int()>;

// Options every GPU subcommand takes.
struct DeviceOptions {
  std::string device;
  bool validation = false;
};
void addDeviceOptions(CLI::App &cmd, DeviceOptions &options);

Command addRenderCommand(CLI::App &app);    // cmd_render.cpp
Command addInfoCommand(CLI::App &app);      // cmd_info.cpp
Command addReferenceCommand(CLI::App &app); // cmd_reference.cpp: the exact CPU reference image
Command addCompareCommand(CLI::App &app);   // cmd_compare.cpp: image metrics and heat-map
Command addCheckCommand(CLI::App &app);     // cmd_check.cpp: the numerical hard-case checker
Command addBenchCommand(CLI::App &app);     // cmd_bench.cpp: the accuracy-vs-time benchmark
Command addViewCommand(CLI::App &app);      // cmd_view.cpp: the interactive window
Command addBatchCommand(CLI::App &app);     // cmd_batch.cpp: many renders from a job file

// --size WIDTHxHEIGHT: overrides the output size (each in 1..kMaxImageExtent); empty leaves it.
Result<void> applySize(const std::string &text, Output &output);

// Prints "shadelab: error: MESSAGE" and returns the failure exit status.
int fail(const std::string &message);

} // namespace sl::app
