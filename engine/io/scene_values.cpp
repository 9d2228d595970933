#include "io/scene_values.h"

#include <cfloat>
#include <cmath>

#include "io/scene_loader.h"

namespace sl {

double readFloatValue(const JsonNode &n) {
  const double v = readNumber(n);
  if (std::fabs(v) > double(FLT_MAX))
    failAt(n, fmt::format("is out of range of a 32-bit float (|x| ≤ {}), got {}", FLT_MAX, v));
  return v;
}

float readFloat(const JsonNode &n) { return float(readFloatValue(n)); }

float readFloatAtLeast(const JsonNode &n, double min) {
  const double v = readFloatValue(n);
  if (!(v >= min)) failAt(n, fmt::format("must be ≥ {}, got {}", min, v));
  return float(v);
}

float readPositive(const JsonNode &n) {
  const double v = readFloatValue(n);
  if (!(v > 0.0)) failAt(n, fmt::format("must be > 0, got {}", v));
  if (float(v) == 0.0f) failAt(n, fmt::format("is too small for a 32-bit float, got {}", v));
  return float(v);
}

glm::vec3 readVec3(const JsonNode &n) {
  const auto a = readArray<3>(n, "numbers", readFloat);
  return {a[0], a[1], a[2]};
}

glm::vec3 readColor(const JsonNode &n) {
  const auto a = readArray<3>(n, "numbers (r, g, b)",
                              [](const JsonNode &c) { return readFloatAtLeast(c, 0.0); });
  return {a[0], a[1], a[2]};
}

glm::vec3 readDirection(const JsonNode &n) {
  const glm::vec3 d = readVec3(n);
  const double length = glm::length(glm::dvec3(d));
  if (!(length > 0.0) || !std::isfinite(length)) failAt(n, "must not be zero-length");
  return normalizedDirection(d);
}

bool readColorspace(const JsonNode &n) {
  const std::string cs = readString(n);
  if (cs != "srgb" && cs != "linear")
    failAt(n, fmt::format("must be \"srgb\" or \"linear\", got '{}'", cs));
  return cs == "srgb";
}

std::filesystem::path readFilePath(const JsonNode &n, const std::filesystem::path &dir) {
  const std::string name = readString(n);
  if (name.empty()) failAt(n, "must not be empty");
  return dir / name;
}

TextureImage readImageFile(const JsonNode &n, const std::filesystem::path &dir, bool colour) {
  Result<TextureImage> loaded = loadTextureImage(readFilePath(n, dir), colour);
  if (!loaded) failAt(n, loaded.error().message);
  return std::move(*loaded);
}

std::string withArticle(std::string_view noun) {
  const bool vowel =
      !noun.empty() && std::string_view("aeiou").find(noun[0]) != std::string_view::npos;
  return fmt::format("{} {}", vowel ? "an" : "a", noun);
}

float readExposure(const JsonNode &n) {
  const double stops = readNumber(n);
  if (!(std::abs(stops) <= kMaxExposureStops))
    failAt(n, fmt::format("must be a number of stops in [{}, {}], got {}", -kMaxExposureStops,
                          kMaxExposureStops, stops));
  return float(stops);
}

Tonemap readTonemap(const JsonNode &n) {
  const std::string name = readString(n);
  if (const std::optional<Tonemap> t = parseTonemap(name)) return *t;
  failAt(n, fmt::format("unknown tonemap '{}'{}; expected none, reinhard, aces or neutral", name,
                        tonemapSpellingHint(name)));
}

} // namespace sl
