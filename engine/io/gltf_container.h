#pragma once
// The first stage of the glTF import: the container. A .glb is split into its JSON and BIN
// chunks (checked here, not by tinygltf, whose GLB reader refuses unknown chunks and is loose
// about lengths); the JSON is parsed with a bound on its depth; "data:" URIs are checked for the
// base64 that tinygltf decodes the same way.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "io/gltf_json.h"

namespace sl::gltf {

struct Container {
  std::string_view json;
  std::span<const std::uint8_t> bin; // the GLB BIN chunk; empty for .gltf
  bool glb = false;
};

// The bytes of a .glb (by its "glTF" magic) or of a .gltf (its JSON), which must outlive the
// container.
Container splitContainer(const std::uint8_t *data, std::size_t size);

// A GLB in the exact layout tinygltf accepts: the JSON chunk padded with spaces, the BIN chunk
// (if any) padded with zeros, nothing else.
std::vector<std::uint8_t> canonicalGlb(std::string_view json, std::span<const std::uint8_t> bin);

// The document; JSON nested deeper than tinygltf can safely convert is refused.
Json parseJson(std::string_view text);

// The decoded size of the "data:" URI `uri` (a string), checked; nullopt for other URIs.
std::optional<std::uint64_t> dataUriSize(const Node &uri);

} // namespace sl::gltf
