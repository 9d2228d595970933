// shadelab bench: being written (see the open issue); registered so the CLI layout is fixed.
#include "apps/shadelab/commands.h"

namespace sl::app {

Command addBenchCommand(CLI::App &app) {
  app.add_subcommand("bench", "(in progress)");
  return [] { return fail("'bench' is in progress in this build"); };
}

} // namespace sl::app
