// shadelab reference: being written (see the open issue); registered so the CLI layout is fixed.
#include "apps/shadelab/commands.h"

namespace sl::app {

Command addReferenceCommand(CLI::App &app) {
  app.add_subcommand("reference", "(in progress)");
  return [] { return fail("'reference' is in progress in this build"); };
}

} // namespace sl::app
