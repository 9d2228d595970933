#pragma once
// The one line shadelab prints for a command line it cannot run, before it exits with kExitUsage
// (commands.h). CLI11's own texts say "A subcommand is required" for a misspelt command, "The
// following arguments were not expected" for a misspelt option and ": Value …" for a hidden
// option's bad value; this names the command or option and, as the scene loader does for a
// misspelt field, suggests the nearest one (core/text.h spellingHint):
//   unknown command 'rendr'; did you mean 'render'?
//   unknown option '--shadng' for 'render'; did you mean '--shading'?
//   render: --samples: Value 100 not in range 1 to 64 (see 'shadelab render --help')
#include <string>

#include <CLI/CLI.hpp>

namespace sl::app {

// `error` was thrown by app.parse(...) and is not a request for help or the version (their exit
// code is 0). The text has no "shadelab: error: " prefix and no line break.
std::string usageErrorMessage(const CLI::App &app, const CLI::ParseError &error);

} // namespace sl::app
