#pragma once
// The one place messages go: stderr, with a level prefix. Vulkan validation messages are routed
// here too (engine/gpu/context.cpp). Quiet by default; --verbose raises the level.
#include <fmt/format.h>

#include <string>
#include <string_view>

namespace sl::log {

enum class Level { Debug = 0, Info = 1, Warning = 2, Error = 3 };

void setLevel(Level level);
Level level();
void write(Level level, std::string_view message);

// A warning printed once per process: the same text warned again is dropped, so a batch that
// loads a scene once per job, or a renderer that checks it every frame, says it once. The text
// names its file and subject, so different problems never share one. Thread-safe.
void warnOnce(std::string message);

template <class... Args> void debug(fmt::format_string<Args...> f, Args &&...args) {
  if (level() <= Level::Debug) write(Level::Debug, fmt::format(f, std::forward<Args>(args)...));
}
template <class... Args> void info(fmt::format_string<Args...> f, Args &&...args) {
  if (level() <= Level::Info) write(Level::Info, fmt::format(f, std::forward<Args>(args)...));
}
template <class... Args> void warn(fmt::format_string<Args...> f, Args &&...args) {
  write(Level::Warning, fmt::format(f, std::forward<Args>(args)...));
}
template <class... Args> void error(fmt::format_string<Args...> f, Args &&...args) {
  write(Level::Error, fmt::format(f, std::forward<Args>(args)...));
}

} // namespace sl::log
