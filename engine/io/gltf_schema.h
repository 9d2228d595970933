#pragma once
// The second stage of the glTF import: the JSON against the subset of the glTF 2.0 schema this
// importer reads — every type, index, enum and byte range. tinygltf skips properties of the
// wrong type silently; this check is what turns them into errors, and it is why tinygltf can
// never index out of range afterwards (docs/gltf.md).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "io/gltf_container.h"
#include "io/gltf_json.h"

namespace sl::gltf {

// Sizes of the root arrays, for index checks.
struct Counts {
  std::size_t accessors = 0, animations = 0, bufferViews = 0, buffers = 0, cameras = 0, images = 0,
              materials = 0, meshes = 0, nodes = 0, samplers = 0, scenes = 0, skins = 0,
              textures = 0, lights = 0;
};

// What the check learns that later stages need.
struct Plan {
  Counts counts;
  std::vector<std::uint64_t> bufferLengths;
  std::vector<bool> usedImages; // used by some material's base colour texture
};

// Accessor component types (glTF 2.0, 3.6.2.2).
inline constexpr std::uint64_t kByte = 5120, kUnsignedByte = 5121, kShort = 5122,
                               kUnsignedShort = 5123, kUnsignedInt = 5125, kFloat = 5126;

inline std::uint64_t componentBytes(std::uint64_t componentType) {
  switch (componentType) {
  case kByte:
  case kUnsignedByte:
    return 1;
  case kShort:
  case kUnsignedShort:
    return 2;
  default:
    return 4;
  }
}

// `c` is the container the JSON came from (a GLB's binary chunk is buffer 0's data).
Plan checkSchema(const Json &json, const Container &c);

} // namespace sl::gltf
