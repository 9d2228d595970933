#include "batch/job_messages.h"

#include <algorithm>
#include <vector>

#include <fmt/format.h>

#include "io/scene_loader.h"

namespace sl {

namespace {

std::string oneLine(std::string_view text) {
  std::string out;
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n')
      out += "\\n";
    else if (c == '\r')
      out += "\\r";
    else if (c == '\t')
      out += "\\t";
    else if (u < 0x20 || u == 0x7f)
      out += fmt::format("\\x{:02x}", u);
    else
      out += c;
  }
  return out;
}

std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// The loader names the source it was given; fragments are parsed under this name, which no real
// file has, so that its prefix can be replaced reliably.
constexpr std::string_view kFragmentSource = "<job fragment>";

} // namespace

Error fileError(const std::filesystem::path &file, std::string_view path,
                std::string_view problem) {
  return Error{oneLine(path.empty() ? fmt::format("{}: {}", file.string(), problem)
                                    : fmt::format("{}: {}: {}", file.string(), path, problem))};
}

std::string spellingHint(std::string_view name, std::span<const std::string_view> candidates) {
  std::string_view best;
  std::size_t bestDistance = 3;
  for (std::string_view c : candidates) {
    const std::size_t d = editDistance(name, c);
    if (d < bestDistance) best = c, bestDistance = d;
  }
  return best.empty() ? std::string() : fmt::format("; did you mean '{}'?", best);
}

Result<Scene> parseSceneFragment(const std::string &text, const std::filesystem::path &file,
                                 std::span<const FieldOrigin> origins) {
  Result<Scene> scene = parseScene(text, std::string(kFragmentSource));
  if (scene) return scene;
  // "<job fragment>: lights[0].attenuation: problem" -> "FILE: ORIGIN[0].attenuation: problem"
  std::string_view rest = scene.error().message;
  const std::string prefix = fmt::format("{}: ", kFragmentSource);
  if (rest.substr(0, prefix.size()) == prefix) rest.remove_prefix(prefix.size());
  for (const FieldOrigin &o : origins) {
    const std::string_view key = o.key;
    if (rest.substr(0, key.size()) == key && rest.size() > key.size() &&
        std::string_view(".[:").find(rest[key.size()]) != std::string_view::npos)
      return Error{
          oneLine(fmt::format("{}: {}{}", file.string(), o.path, rest.substr(key.size())))};
  }
  return fileError(file, "", rest);
}

} // namespace sl
