#pragma once
// What the performance programs (benchmarks/perf_*.cpp) share on the command line: CLI11 with
// shadelab's error format ("PROGRAM: error: ... (see --help)", a non-zero exit status) and
// options that take a pair of counts, WIDTHxHEIGHT or SEGMENTSxRINGS.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

namespace sl::perf {

struct CountPair {
  std::uint32_t first = 0, second = 0; // width and height, or segments and rings
};

// "AxB" (or "AXB") with two unsigned integers and nothing else.
inline std::optional<CountPair> parseCountPair(const std::string &text) {
  unsigned a = 0, b = 0;
  char x = 0, extra = 0;
  if (text.empty() || text[0] == '-' ||
      std::sscanf(text.c_str(), "%u%c%u%c", &a, &x, &b, &extra) != 3 || (x != 'x' && x != 'X'))
    return std::nullopt;
  return CountPair{a, b};
}

// An option whose value is `format` (e.g. "WIDTHxHEIGHT"), each count within [min, max]; a value
// that is not is an error naming the option.
inline CLI::Option *addCountPairOption(CLI::App &app, const std::string &name, CountPair &value,
                                       const std::string &help, const std::string &format,
                                       CountPair min, CountPair max) {
  const CLI::Validator valid(
      [format, min, max](std::string &text) -> std::string {
        const std::optional<CountPair> p = parseCountPair(text);
        if (!p) return "expected " + format + ", got '" + text + "'";
        auto range = [](std::uint32_t lo, std::uint32_t hi) {
          return std::to_string(lo) + ".." + (hi == ~0u ? "" : std::to_string(hi));
        };
        if (p->first < min.first || p->first > max.first || p->second < min.second ||
            p->second > max.second)
          return text + ": expected " + format + " with " + range(min.first, max.first) + " x " +
                 range(min.second, max.second);
        return "";
      },
      format);
  CLI::Option *option =
      app.add_option_function<std::string>(
             name, [&value](const std::string &text) { value = *parseCountPair(text); }, help)
          ->check(valid);
  if (value.first || value.second)
    option->default_str(std::to_string(value.first) + "x" + std::to_string(value.second));
  return option;
}

// --dir: the scratch folder for `what`, `name` in the temporary folder unless given, which the
// program removes when it is done.
inline void addScratchFolderOption(CLI::App &app, std::filesystem::path &dir,
                                   const std::string &name, const std::string &what) {
  dir = std::filesystem::temp_directory_path() / name;
  app.add_option("--dir", dir,
                 "scratch folder for " + what + ", removed afterwards (default: " + name +
                     " in the temporary folder)");
}

// Parses the command line; returns the exit status to leave with (0 after --help), or nothing
// to go on.
inline std::optional<int> parseCommandLine(CLI::App &app, int argc, char **argv) {
  const std::string program = app.get_name();
  app.failure_message([program](const CLI::App *, const CLI::Error &e) {
    return program + ": error: " + e.what() + " (see --help)\n";
  });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError &e) {
    return app.exit(e);
  }
  return std::nullopt;
}

} // namespace sl::perf
