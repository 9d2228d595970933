#include "core/log.h"

#include <atomic>
#include <cstdio>
#include <mutex>
#include <set>

namespace sl::log {

namespace {
std::atomic<Level> gLevel{Level::Warning};
} // namespace

void setLevel(Level level) { gLevel = level; }
Level level() { return gLevel; }

void write(Level level, std::string_view message) {
  static const char *const kPrefix[] = {"debug: ", "", "warning: ", "error: "};
  std::fprintf(stderr, "%s%.*s\n", kPrefix[int(level)], int(message.size()), message.data());
}

void warnOnce(std::string message) {
  static std::mutex mutex;
  static std::set<std::string> warned;
  std::lock_guard lock(mutex);
  if (warned.insert(message).second) write(Level::Warning, message);
}

} // namespace sl::log
