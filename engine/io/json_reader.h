#pragma once
// A JSON value with its path ("lights[2].attenuation"), and the readers that the file formats
// here build on: the scene loader (docs/scene-format.md), the batch job parser (docs/batch.md)
// and the glTF schema check (docs/gltf.md). A reader that finds a problem throws
// JsonError{path, problem}; the format's boundary turns it into one line,
//   FILE: PATH: problem
// (fileError; readJsonText does that for scene and job files). Problems read "must be …, got …"
// and name the value they got as describeJson does, so that all three formats phrase them alike;
// where a format words a check its own way, it keeps that check and builds on these.
//
// The templates take nlohmann::ordered_json (scene and job files: the file's order, so that the
// first bad field in the file is the one reported) and nlohmann::json (glTF).
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <string_view>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/result.h"

namespace sl {

// How a path spells a key that is not a plain name.
struct PathStyle {
  std::string_view punctuation;               // allowed in a plain key, besides letters and digits
  std::string (*quote)(std::string_view key); // the key in brackets otherwise: parent[QUOTED]
};

// Scene and job files: `materials.steel`, `materials["brushed steel"]` (a JSON string).
extern const PathStyle kJsonPaths;

// "parent.key" ("key" at the root), or parent[QUOTED] for a key that is not plain.
std::string keyPath(const PathStyle &style, std::string_view parent, std::string_view key);
std::string indexPath(std::string_view parent, std::size_t index);

template <class Json> struct BasicJsonNode {
  const Json *json = nullptr; // null for an absent member, whose path says where it would be
  std::string path;           // "" for the document itself
  const PathStyle *style = &kJsonPaths;
  explicit operator bool() const { return json != nullptr; }
  const Json &operator*() const { return *json; }
  const Json *operator->() const { return json; }
};
using JsonNode = BasicJsonNode<nlohmann::ordered_json>;

// What the readers throw.
struct JsonError {
  std::string path; // "" for the whole document
  std::string problem;
};

[[noreturn]] void failAt(std::string path, std::string problem);
template <class Json> [[noreturn]] void failAt(const BasicJsonNode<Json> &n, std::string problem) {
  failAt(n.path, std::move(problem));
}

// How a message names a value it did not expect: "null", "true", "the string \"x\"", "an array
// of 2 elements", "an object", "1.5". Long strings and numbers are cut at 40 characters; invalid
// UTF-8 is replaced rather than thrown on.
template <class Json> std::string describeJson(const Json &j) {
  auto clip = [](std::string s) { return s.size() > 40 ? s.substr(0, 37) + "..." : s; };
  switch (j.type()) {
  case Json::value_t::null:
    return "null";
  case Json::value_t::boolean:
    return j.template get<bool>() ? "true" : "false";
  case Json::value_t::string:
    return "the string " + clip(j.dump(-1, ' ', false, Json::error_handler_t::replace));
  case Json::value_t::array:
    return fmt::format("an array of {} element{}", j.size(), j.size() == 1 ? "" : "s");
  case Json::value_t::object:
    return "an object";
  default:
    return clip(j.dump(-1, ' ', false, Json::error_handler_t::replace));
  }
}

// ---- moving through a document -----------------------------------------------------------------

// `object` must be an object (expectObject); the result is null when the key is absent.
template <class Json>
BasicJsonNode<Json> member(const BasicJsonNode<Json> &object, std::string_view key);
template <class Json>
BasicJsonNode<Json> element(const BasicJsonNode<Json> &array, std::size_t index);

// Calls visit(key, node) for each member of the object `object`, in the document's order.
template <class Json, class Visit>
void forEachMember(const BasicJsonNode<Json> &object, Visit visit) {
  for (auto it = object->begin(); it != object->end(); ++it)
    visit(it.key(), BasicJsonNode<Json>{&it.value(), keyPath(*object.style, object.path, it.key()),
                                        object.style});
}

template <class Json> void expectObject(const BasicJsonNode<Json> &n);
template <class Json> void expectArray(const BasicJsonNode<Json> &n);

// Calls visit(node, index) for each element of `array`, which must be an array.
template <class Json, class Visit>
void forEachElement(const BasicJsonNode<Json> &array, Visit visit) {
  expectArray(array);
  for (std::size_t i = 0; i < array->size(); ++i) visit(element(array, i), i);
}

// ---- the fields of an object -------------------------------------------------------------------

using FieldNames = std::span<const std::string_view>;

// How checkFields words an unknown field.
enum class UnknownField {
  HintOrList,  // "unknown field; did you mean 'x'?", else "…; expected one of: a, b" (scenes)
  HintAndList, // "unknown field; did you mean 'x'?; expected one of: a, b" (job files)
};

struct FieldCheck {
  // Keys of the object's other variants (light or mesh types): such a key is reported as
  // "does not apply to <variant>" rather than unknown.
  FieldNames otherVariants = {};
  std::string variant = {}; // "a point light"
  UnknownField unknown = UnknownField::HintOrList;
};

// `object` must be an object whose every key is in `allowed`.
void checkFields(const JsonNode &object, FieldNames allowed, const FieldCheck &check = {});

// ---- values ------------------------------------------------------------------------------------

template <class Json> double numberValue(const BasicJsonNode<Json> &n); // any number
template <class Json> double readNumber(const BasicJsonNode<Json> &n);  // a finite one
template <class Json> bool readBool(const BasicJsonNode<Json> &n);
template <class Json> std::string readString(const BasicJsonNode<Json> &n);

// An integer, saturated to the int64 range so that range checks report huge values. A float
// with an integral value (800.0, from a tool that writes every number as a float) is one.
std::int64_t readInteger(const JsonNode &n);
// In [min, max]; the messages show the number as written.
std::uint32_t readIntegerIn(const JsonNode &n, std::int64_t min, std::int64_t max);

// A JSON array of exactly N elements, each read by `read(node)`; `what` names them in the
// message ("numbers (r, g, b)").
template <std::size_t N, class Json, class Read>
auto readArray(const BasicJsonNode<Json> &n, std::string_view what, Read read) {
  if (!n->is_array() || n->size() != N)
    failAt(n, fmt::format("must be an array of {} {}, got {}", N, what, describeJson(*n)));
  std::array<decltype(read(element(n, 0))), N> out;
  for (std::size_t i = 0; i < N; ++i) out[i] = read(element(n, i));
  return out;
}

// A string naming one of `values` by name(value); `what` names the kind ("light type").
template <class Json, class Enum, std::size_t N, class Name>
Enum readEnum(const BasicJsonNode<Json> &n, const std::array<Enum, N> &values,
              std::string_view what, Name name) {
  const std::string text = readString(n);
  std::string expected;
  for (std::size_t i = 0; i < N; ++i) {
    if (text == name(values[i])) return values[i];
    expected += fmt::format("{}{}", i == 0 ? "" : i + 1 == N ? " or " : ", ", name(values[i]));
  }
  failAt(n, fmt::format("unknown {} '{}'; expected {}", what, text, expected));
}

// The same, named by toString(value).
template <class Json, class Enum, std::size_t N>
Enum readEnum(const BasicJsonNode<Json> &n, const std::array<Enum, N> &values,
              std::string_view what) {
  return readEnum(n, values, what, [](Enum e) { return toString(e); });
}

// ---- documents ---------------------------------------------------------------------------------

// "FILE: PATH: problem", or "FILE: problem" for an empty path; control characters escaped.
Error fileError(const std::filesystem::path &file, std::string_view path, std::string_view problem);

// nlohmann's message without its "[json.exception.parse_error.101] " prefix.
std::string_view withoutExceptionId(std::string_view what);

// Parses `text` (JSON with comments) and calls read(root). A duplicate key (which the parser
// would collapse) and a number out of range (which it reports without a position) are errors
// naming their path. Returns the first problem as fileError(source, …): a JsonError, a syntax
// error, another exception's message, or an Error that read throws (returned as it is).
Result<void> readJsonText(std::string_view text, const std::filesystem::path &source,
                          const std::function<void(const JsonNode &root)> &read);

} // namespace sl
