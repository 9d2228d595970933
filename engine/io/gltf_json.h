#pragma once
// The glTF side of the JSON-with-path layer (json_reader.h): paths as glTF tools print them
// ("meshes[0].primitives[1].attributes.POSITION", "extensions['my ext']"), and the readers the
// schema check (gltf_schema.h) and the external files (gltf_files.h) build on. Most read an
// optional member: absent is fine, present must be right. Problems are thrown as JsonError; the
// import's boundary prefixes the file name.
#include <cfloat>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "io/json_reader.h"

namespace sl::gltf {

using Json = nlohmann::json;
using Node = BasicJsonNode<Json>;

// tinygltf stores some integers (sparse counts and offsets, texCoord) as int.
inline constexpr std::uint64_t kMaxInt = 0x7fffffff;

// Keys of letters, digits and '_' are plain; others are quoted by nameForMessage.
extern const PathStyle kGltfPaths;

// The document itself, with glTF paths.
Node documentNode(const Json &json);

// The member `key`, which must be there ("is required").
Node required(const Node &object, std::string_view key);

// A non-negative integer (an integral float such as 1.0 is not one) in [min, max].
std::uint64_t readUnsigned(const Node &f, std::uint64_t min, std::uint64_t max);
// A finite number in [min, max]: by default, one that stays finite as a float.
double readNumberIn(const Node &f, double min = -FLT_MAX, double max = FLT_MAX);
// An index into the root array `array` (which has `count` elements).
std::uint64_t readIndex(const Node &f, std::size_t count, std::string_view array);

std::optional<std::uint64_t> optUnsigned(const Node &o, std::string_view key, std::uint64_t min,
                                         std::uint64_t max);
std::optional<double> optNumber(const Node &o, std::string_view key, double min = -FLT_MAX,
                                double max = FLT_MAX);
std::optional<std::uint64_t> optIndex(const Node &o, std::string_view key, std::size_t count,
                                      std::string_view array);
void optString(const Node &o, std::string_view key);
void optBool(const Node &o, std::string_view key);
// A string, or an integer, that is one of `allowed`.
void optStringEnum(const Node &o, std::string_view key, std::span<const std::string_view> allowed,
                   bool isRequired = false);
void optIntEnum(const Node &o, std::string_view key, std::span<const std::uint64_t> allowed,
                bool isRequired = false);
// A number array of `minLength`..`maxLength` elements, each in [min, max].
void optNumbers(const Node &o, std::string_view key, std::size_t minLength, std::size_t maxLength,
                double min = -FLT_MAX, double max = FLT_MAX);
// An array of distinct indices into `array`.
std::vector<std::uint64_t> optIndices(const Node &o, std::string_view key, std::size_t count,
                                      std::string_view array);

// The properties every glTF object may have: name, extensions (an object of objects), extras.
void checkCommon(const Node &o);

// Calls check(element, index) for each element of the root array `key`, which must hold objects
// (each with checkCommon's properties).
template <class Check> void forEachObject(const Node &root, std::string_view key, Check check) {
  if (const Node array = member(root, key))
    forEachElement(array, [&](const Node &e, std::size_t i) {
      expectObject(e);
      checkCommon(e);
      check(e, i);
    });
}

} // namespace sl::gltf
