#pragma once
// EXT_meshopt_compression (gltfpack -cc): buffer views stored compressed by meshoptimizer's
// codecs, decoded with libmeshoptimizer before anything reads them. The schema stage checks each
// view's extension (checkMeshoptView) and records it in the Plan; after tinygltf has loaded the
// buffers, decodeMeshoptViews decodes every such view into a buffer of its own and points the view
// at it, so that accessors and images read decoded bytes through the one bounds-checked path
// (gltf_accessors.h). A fallback buffer (the extension's `"fallback": true`) may have no data:
// only compressed views may refer to it, and its bytes are never read.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "io/gltf_budget.h"
#include "io/gltf_json.h"

namespace tinygltf {
class Model;
}

namespace sl::gltf {

enum class MeshoptMode { Attributes, Triangles, Indices };
enum class MeshoptFilter { None, Octahedral, Quaternion, Exponential };

// One compressed view: `count` elements of `stride` bytes decoded from `length` bytes at `offset`
// of buffer `buffer`.
struct MeshoptView {
  std::size_t view = 0;
  std::uint64_t buffer = 0, offset = 0, length = 0, stride = 0, count = 0;
  MeshoptMode mode = MeshoptMode::Attributes;
  MeshoptFilter filter = MeshoptFilter::None;
};

// Whether buffer `b` is a fallback buffer (its EXT_meshopt_compression says `"fallback": true`).
bool isFallbackBuffer(const Node &b);

// Checks bufferView `v`'s EXT_meshopt_compression `ext` against the extension's rules (modes,
// filters and the strides each allows, the compressed range within its buffer, a decoded size
// that covers the view and that so many compressed bytes can hold).
MeshoptView checkMeshoptView(const Node &ext, std::size_t view, std::uint64_t viewLength,
                             const std::vector<std::uint64_t> &bufferLengths);

// Decodes `views` into new buffers of `model` (charged to `cost` before each is allocated) and
// points each bufferView at its decoded bytes. Malformed or truncated data fails the import with
// one line naming the view.
void decodeMeshoptViews(tinygltf::Model &model, const std::vector<MeshoptView> &views,
                        ImportCost &cost);

} // namespace sl::gltf
