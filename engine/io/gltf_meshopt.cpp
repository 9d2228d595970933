#include "io/gltf_meshopt.h"

#include <algorithm>
#include <array>
#include <string_view>

#include <fmt/format.h>
#include <meshoptimizer.h>
#include <tiny_gltf.h>

#include "io/gltf_messages.h"

namespace sl::gltf {

namespace {

constexpr std::array<std::string_view, 3> kModes = {"ATTRIBUTES", "TRIANGLES", "INDICES"};
constexpr std::array<std::string_view, 4> kFilters = {"NONE", "OCTAHEDRAL", "QUATERNION",
                                                      "EXPONENTIAL"};

// Beyond any budget, and small enough that count × byteStride (≤ 256) cannot overflow.
constexpr std::uint64_t kMaxCount = UINT64_MAX >> 10;

// The most decoded bytes one compressed byte can stand for, from the bitstreams the extension
// specifies: the vertex codec spends at least 2 header bits on each group of 16 bytes of a byte
// column, so at least 1 byte per 64 decoded; the triangle codec at least one code byte per
// triangle; the index sequence codec at least one byte per index. A count beyond these cannot be
// true, and is refused before anything is allocated for it.
std::uint64_t mostElements(MeshoptMode mode, std::uint64_t length, std::uint64_t stride) {
  length = std::min(length, kMaxCount); // no overflow below
  switch (mode) {
  case MeshoptMode::Attributes:
    return length * 64 / stride;
  case MeshoptMode::Triangles:
    return length * 3;
  default:
    return length;
  }
}

template <std::size_t N>
std::size_t enumIndex(const Node &o, std::string_view key,
                      const std::array<std::string_view, N> &names) {
  const Node f = member(o, key);
  if (!f) return 0;
  for (std::size_t i = 0; i < N; ++i)
    if (*f == names[i]) return i;
  return 0; // unreachable: optStringEnum checked it
}

void checkStride(const Node &ext, const MeshoptView &m) {
  const Node stride = member(ext, "byteStride");
  auto expect = [&](bool ok, std::string_view what) {
    if (!ok) failAt(stride, fmt::format("must be {}, got {}", what, m.stride));
  };
  if (m.mode == MeshoptMode::Attributes)
    expect(m.stride % 4 == 0 && m.stride <= 256, "a multiple of 4 up to 256 for ATTRIBUTES");
  else
    expect(m.stride == 2 || m.stride == 4, "2 or 4 for TRIANGLES and INDICES");
  if (m.filter != MeshoptFilter::None && m.mode != MeshoptMode::Attributes)
    failAt(member(ext, "filter"), "must be NONE unless mode is ATTRIBUTES");
  if (m.filter == MeshoptFilter::Octahedral) expect(m.stride == 4 || m.stride == 8, "4 or 8");
  if (m.filter == MeshoptFilter::Quaternion) expect(m.stride == 8, "8 for QUATERNION");
  if (m.mode == MeshoptMode::Triangles && m.count % 3 != 0)
    failAt(member(ext, "count"),
           fmt::format("must be a multiple of 3 for TRIANGLES, got {}", m.count));
}

} // namespace

bool isFallbackBuffer(const Node &b) {
  const Node ext = member(b, "extensions");
  const Node meshopt = ext ? member(ext, "EXT_meshopt_compression") : Node{};
  if (!meshopt) return false;
  expectObject(meshopt);
  optBool(meshopt, "fallback");
  return meshopt->value("fallback", false);
}

MeshoptView checkMeshoptView(const Node &ext, std::size_t view, std::uint64_t viewLength,
                             const std::vector<std::uint64_t> &bufferLengths) {
  expectObject(ext);
  checkCommon(ext);
  MeshoptView m;
  m.view = view;
  m.buffer = readIndex(required(ext, "buffer"), bufferLengths.size(), "buffers");
  m.offset = optUnsigned(ext, "byteOffset", 0, UINT64_MAX).value_or(0);
  m.length = readUnsigned(required(ext, "byteLength"), 1, UINT64_MAX);
  m.stride = readUnsigned(required(ext, "byteStride"), 1, 256);
  m.count = readUnsigned(required(ext, "count"), 1, kMaxCount);
  optStringEnum(ext, "mode", kModes, true);
  optStringEnum(ext, "filter", kFilters);
  m.mode = MeshoptMode(enumIndex(ext, "mode", kModes));
  m.filter = MeshoptFilter(enumIndex(ext, "filter", kFilters));
  checkStride(ext, m);
  const std::uint64_t available = bufferLengths[m.buffer];
  if (m.offset > available || m.length > available - m.offset)
    failAt(ext, fmt::format("compressed bytes {}..{} are out of range of buffer {} ({})", m.offset,
                            m.offset + std::min(m.length, UINT64_MAX - m.offset), m.buffer,
                            plural(available, "byte")));
  if (m.count > mostElements(m.mode, m.length, m.stride))
    failAt(member(ext, "count"),
           fmt::format("{} elements of {} bytes cannot be decoded from {} (the codec's limit is "
                       "{})",
                       m.count, m.stride, plural(m.length, "compressed byte"),
                       mostElements(m.mode, m.length, m.stride)));
  if (m.count * m.stride < viewLength)
    failAt(member(ext, "count"),
           fmt::format("{} elements of {} bytes do not fill the bufferView's byteLength {}",
                       m.count, m.stride, viewLength));
  return m;
}

namespace {

void applyFilter(std::vector<unsigned char> &data, const MeshoptView &m) {
  switch (m.filter) {
  case MeshoptFilter::Octahedral:
    meshopt_decodeFilterOct(data.data(), m.count, m.stride);
    break;
  case MeshoptFilter::Quaternion:
    meshopt_decodeFilterQuat(data.data(), m.count, m.stride);
    break;
  case MeshoptFilter::Exponential:
    meshopt_decodeFilterExp(data.data(), m.count, m.stride);
    break;
  default:
    break;
  }
}

// meshoptimizer's decoders: 0 on success, a negative code for malformed or truncated data.
int decode(std::vector<unsigned char> &out, const MeshoptView &m, const unsigned char *in) {
  switch (m.mode) {
  case MeshoptMode::Attributes:
    return meshopt_decodeVertexBuffer(out.data(), m.count, m.stride, in, m.length);
  case MeshoptMode::Triangles:
    return meshopt_decodeIndexBuffer(out.data(), m.count, m.stride, in, m.length);
  default:
    return meshopt_decodeIndexSequence(out.data(), m.count, m.stride, in, m.length);
  }
}

} // namespace

void decodeMeshoptViews(tinygltf::Model &model, const std::vector<MeshoptView> &views,
                        ImportCost &cost) {
  for (const MeshoptView &m : views) {
    const std::string where =
        fmt::format("bufferViews[{}].extensions.EXT_meshopt_compression", m.view);
    const std::vector<unsigned char> &source = model.buffers.at(m.buffer).data;
    if (m.offset > source.size() || m.length > source.size() - m.offset)
      fail(fmt::format("{}: buffer {} has {}, too few for its compressed bytes {}..{} (a fallback "
                       "buffer holds no compressed data)",
                       where, m.buffer, plural(source.size(), "byte"), m.offset,
                       m.offset + m.length));
    // count ≤ kMaxCount (checkMeshoptView): no overflow.
    cost.chargeMemory(m.count * m.stride, where);
    tinygltf::Buffer decoded;
    decoded.data.resize(m.count * m.stride);
    if (const int rc = decode(decoded.data, m, source.data() + m.offset); rc != 0)
      fail(fmt::format(
          "{}: the compressed data is malformed or truncated ({} elements of {} bytes as {}: "
          "meshoptimizer's decoder returned {})",
          where, m.count, m.stride, kModes[std::size_t(m.mode)], rc));
    applyFilter(decoded.data, m);
    tinygltf::BufferView &view = model.bufferViews.at(m.view);
    view.buffer = int(model.buffers.size());
    view.byteOffset = 0;
    model.buffers.push_back(std::move(decoded));
  }
}

} // namespace sl::gltf
