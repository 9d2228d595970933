#include "io/gltf_json.h"

#include <algorithm>
#include <set>

#include "io/gltf_messages.h"

namespace sl::gltf {

namespace {

std::string quoteName(std::string_view key) { return nameForMessage(key); }

} // namespace

const PathStyle kGltfPaths = {"_", quoteName};

Node documentNode(const Json &json) { return Node{&json, "", &kGltfPaths}; }

Node required(const Node &object, std::string_view key) {
  Node f = member(object, key);
  if (!f) failAt(f, "is required");
  return f;
}

std::uint64_t readUnsigned(const Node &f, std::uint64_t min, std::uint64_t max) {
  if (f->is_number_integer() && !f->is_number_unsigned())
    failAt(f, fmt::format("must be ≥ {}, got {}", min, f->get<std::int64_t>()));
  if (!f->is_number_unsigned()) failAt(f, "must be an integer, got " + describeJson(*f));
  const std::uint64_t v = f->get<std::uint64_t>();
  if (v < min) failAt(f, fmt::format("must be ≥ {}, got {}", min, v));
  if (v > max) failAt(f, fmt::format("must be ≤ {}, got {}", max, v));
  return v;
}

double readNumberIn(const Node &f, double min, double max) {
  const double v = readNumber(f);
  if (v < min) failAt(f, fmt::format("must be ≥ {}, got {}", min, v));
  if (v > max) failAt(f, fmt::format("must be ≤ {}, got {}", max, v));
  return v;
}

std::uint64_t readIndex(const Node &f, std::size_t count, std::string_view array) {
  const std::uint64_t v = readUnsigned(f, 0, kMaxInt);
  if (v >= count)
    failAt(f, fmt::format("index {} out of range ({} has {})", v, array, plural(count, "element")));
  return v;
}

std::optional<std::uint64_t> optUnsigned(const Node &o, std::string_view key, std::uint64_t min,
                                         std::uint64_t max) {
  const Node f = member(o, key);
  if (!f) return std::nullopt;
  return readUnsigned(f, min, max);
}

std::optional<double> optNumber(const Node &o, std::string_view key, double min, double max) {
  const Node f = member(o, key);
  if (!f) return std::nullopt;
  return readNumberIn(f, min, max);
}

std::optional<std::uint64_t> optIndex(const Node &o, std::string_view key, std::size_t count,
                                      std::string_view array) {
  const Node f = member(o, key);
  if (!f) return std::nullopt;
  return readIndex(f, count, array);
}

void optString(const Node &o, std::string_view key) {
  if (const Node f = member(o, key)) readString(f);
}

void optBool(const Node &o, std::string_view key) {
  if (const Node f = member(o, key)) readBool(f);
}

void optStringEnum(const Node &o, std::string_view key, std::span<const std::string_view> allowed,
                   bool isRequired) {
  const Node f = isRequired ? required(o, key) : member(o, key);
  if (!f) return;
  if (f->is_string()) {
    const std::string &s = f->get_ref<const std::string &>();
    if (std::find(allowed.begin(), allowed.end(), s) != allowed.end()) return;
  }
  std::string list;
  for (std::string_view a : allowed) list += (list.empty() ? "\"" : ", \"") + std::string(a) + "\"";
  failAt(f, fmt::format("must be one of {}, got {}", list, describeJson(*f)));
}

void optIntEnum(const Node &o, std::string_view key, std::span<const std::uint64_t> allowed,
                bool isRequired) {
  const Node f = isRequired ? required(o, key) : member(o, key);
  if (!f) return;
  const std::uint64_t v = readUnsigned(f, 0, UINT64_MAX);
  if (std::find(allowed.begin(), allowed.end(), v) != allowed.end()) return;
  std::string list;
  for (std::uint64_t a : allowed) list += (list.empty() ? "" : ", ") + std::to_string(a);
  failAt(f, fmt::format("must be one of {}, got {}", list, v));
}

void optNumbers(const Node &o, std::string_view key, std::size_t minLength, std::size_t maxLength,
                double min, double max) {
  const Node f = member(o, key);
  if (!f) return;
  expectArray(f);
  if (f->size() < minLength || f->size() > maxLength)
    failAt(f, minLength == maxLength
                  ? fmt::format("must have {}, got {}", plural(minLength, "number"), f->size())
                  : fmt::format("must have {} to {} numbers, got {}", minLength, maxLength,
                                f->size()));
  for (std::size_t i = 0; i < f->size(); ++i) readNumberIn(element(f, i), min, max);
}

std::vector<std::uint64_t> optIndices(const Node &o, std::string_view key, std::size_t count,
                                      std::string_view array) {
  const Node f = member(o, key);
  if (!f) return {};
  expectArray(f);
  if (f->empty()) failAt(f, "must not be empty");
  std::vector<std::uint64_t> out;
  std::set<std::uint64_t> seen;
  for (std::size_t i = 0; i < f->size(); ++i) {
    const std::uint64_t v = readIndex(element(f, i), count, array);
    if (!seen.insert(v).second) failAt(f, fmt::format("lists {}[{}] twice", array, v));
    out.push_back(v);
  }
  return out;
}

void checkCommon(const Node &o) {
  optString(o, "name");
  if (const Node ext = member(o, "extensions")) {
    expectObject(ext);
    forEachMember(ext, [](const std::string &, const Node &e) { expectObject(e); });
  }
}

} // namespace sl::gltf
