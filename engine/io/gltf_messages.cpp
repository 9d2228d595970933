#include "io/gltf_messages.h"

#include <fmt/format.h>

#include "core/text.h"

namespace sl::gltf {

void fail(std::string message) { throw ImportError{std::move(message)}; }

std::string libraryMessage(std::string_view text) {
  return oneLine(text, {.breaks = "\n\r\t", .collapseSpaces = true, .whenEmpty = "unknown error"});
}

std::string nameForMessage(std::string_view name, std::size_t maxShown) {
  std::string out = "'";
  for (std::size_t i = 0; i < name.size() && i < maxShown; ++i)
    out += (static_cast<unsigned char>(name[i]) < 0x20 || name[i] == 0x7f) ? '?' : name[i];
  if (name.size() > maxShown) out += "...";
  return out + "'";
}

std::string plural(std::uint64_t n, std::string_view word, std::string_view words) {
  if (n == 1) return fmt::format("1 {}", word);
  return words.empty() ? fmt::format("{} {}s", n, word) : fmt::format("{} {}", n, words);
}

} // namespace sl::gltf
