#include "apps/shadelab/usage_error.h"

#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "core/text.h"

namespace sl::app {

namespace {

bool isOptionLike(const std::string &arg) { return arg.size() > 1 && arg[0] == '-'; }

// "--shading=phong" is the option "--shading".
std::string optionName(const std::string &arg) { return arg.substr(0, arg.find('=')); }

std::string joined(const std::vector<std::string> &names) {
  std::string s;
  for (const std::string &n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

std::vector<std::string> commandNames(const CLI::App &app) {
  std::vector<std::string> names;
  for (const CLI::App *sub : app.get_subcommands({})) names.push_back(sub->get_name());
  return names;
}

// The option names `cmd` accepts as they are typed ("--shading", "-o"), its parent's too (the
// subcommands fall through to it: `shadelab render … -v`); hidden options are not offered.
std::vector<std::string> optionNames(const CLI::App &cmd) {
  std::vector<std::string> names;
  for (const CLI::App *app = &cmd; app; app = app->get_parent())
    for (const CLI::Option *o : app->get_options()) {
      if (o->get_group().empty()) continue;
      for (const std::string &l : o->get_lnames()) names.push_back("--" + l);
      for (const std::string &s : o->get_snames()) names.push_back("-" + s);
    }
  return names;
}

std::string hint(const std::string &name, const std::vector<std::string> &candidates) {
  const std::vector<std::string_view> views(candidates.begin(), candidates.end());
  return spellingHint(name, views);
}

// The command's name as typed after "shadelab", or "shadelab" itself.
std::string commandLabel(const CLI::App &cmd) {
  return cmd.get_parent() ? cmd.get_name() : std::string("shadelab");
}

std::string seeHelp(const CLI::App &cmd) {
  return cmd.get_parent() ? fmt::format("see 'shadelab {} --help'", cmd.get_name())
                          : std::string("see 'shadelab --help'");
}

// The first argument that no command or option took, named, or "" when every one was taken.
std::string unexpectedArgument(const CLI::App &app, const CLI::App &cmd) {
  for (const CLI::App *where : {&cmd, &app}) {
    for (const std::string &arg : where->remaining()) {
      if (isOptionLike(arg)) {
        const std::string name = optionName(arg);
        const std::string h = hint(name, optionNames(cmd));
        return fmt::format("unknown option '{}' for '{}'{}", name, commandLabel(cmd),
                           h.empty() ? "; " + seeHelp(cmd) : h);
      }
      if (!cmd.get_parent()) {
        const std::vector<std::string> commands = commandNames(app);
        const std::string h = hint(arg, commands);
        return fmt::format("unknown command '{}'{}", arg,
                           h.empty() ? "; expected one of: " + joined(commands) : h);
      }
      return fmt::format("unexpected argument '{}' for '{}'; {}", arg, commandLabel(cmd),
                         seeHelp(cmd));
    }
  }
  return {};
}

} // namespace

std::string usageErrorMessage(const CLI::App &app, const CLI::ParseError &error) {
  const std::vector<CLI::App *> parsed = app.get_subcommands();
  const CLI::App &cmd = parsed.empty() ? app : *parsed.front();
  // A misspelt name explains the other errors it causes (a required option "missing" because
  // its name was misspelt), so it is reported first.
  if (std::string unexpected = unexpectedArgument(app, cmd); !unexpected.empty()) return unexpected;
  if (parsed.empty())
    return fmt::format("no command given; expected one of: {}", joined(commandNames(app)));
  return fmt::format("{}: {} ({})", cmd.get_name(), oneLine(error.what(), {}), seeHelp(cmd));
}

} // namespace sl::app
