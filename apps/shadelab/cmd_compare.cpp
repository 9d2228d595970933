// shadelab compare: being written (see the open issue); registered so the CLI layout is fixed.
#include "apps/shadelab/commands.h"

namespace sl::app {

Command addCompareCommand(CLI::App &app) {
  app.add_subcommand("compare", "(in progress)");
  return [] { return fail("'compare' is in progress in this build"); };
}

} // namespace sl::app
