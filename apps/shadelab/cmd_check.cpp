// shadelab check: being written (see the open issue); registered so the CLI layout is fixed.
#include "apps/shadelab/commands.h"

namespace sl::app {

Command addCheckCommand(CLI::App &app) {
  app.add_subcommand("check", "(in progress)");
  return [] { return fail("'check' is in progress in this build"); };
}

} // namespace sl::app
