#pragma once
// Small glTF files built in memory for the glTF importer's tests (test_gltf_*.cpp): a document
// with one buffer embedded as a base64 data URI, GLB framing, and the checks the tests share.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "io/gltf_import.h"

namespace sl::gltf_test {

using Json = nlohmann::json;

inline std::string base64(const std::vector<std::uint8_t> &bytes) {
  static const char *kChars = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t n = std::uint32_t(bytes[i]) << 16 |
                            (i + 1 < bytes.size() ? std::uint32_t(bytes[i + 1]) << 8 : 0) |
                            (i + 2 < bytes.size() ? bytes[i + 2] : 0);
    out += kChars[n >> 18 & 63];
    out += kChars[n >> 12 & 63];
    out += i + 1 < bytes.size() ? kChars[n >> 6 & 63] : '=';
    out += i + 2 < bytes.size() ? kChars[n & 63] : '=';
  }
  return out;
}

// A glTF document with one buffer that grows as views are added; finish() embeds it.
struct Builder {
  Json doc = {{"asset", {{"version", "2.0"}}}};
  std::vector<std::uint8_t> bin;

  template <class T> int view(const std::vector<T> &values, int stride = 0) {
    while (bin.size() % 4) bin.push_back(0);
    const std::size_t offset = bin.size();
    bin.resize(offset + values.size() * sizeof(T));
    std::memcpy(bin.data() + offset, values.data(), values.size() * sizeof(T));
    Json v = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", values.size() * sizeof(T)}};
    if (stride) v["byteStride"] = stride;
    doc["bufferViews"].push_back(v);
    return int(doc["bufferViews"].size() - 1);
  }
  int accessor(int view, int componentType, std::size_t count, const char *type, Json extra = {}) {
    Json a = {{"componentType", componentType}, {"count", count}, {"type", type}};
    if (view >= 0) a["bufferView"] = view;
    if (extra.is_object()) a.update(extra);
    doc["accessors"].push_back(a);
    return int(doc["accessors"].size() - 1);
  }
  int floats(const std::vector<float> &v, const char *type, int components) {
    return accessor(view(v), 5126, v.size() / std::size_t(components), type);
  }
  // One mesh of one primitive, instanced by one node in scene 0; returns the node index.
  int meshNode(Json primitive, Json node = Json::object()) {
    doc["meshes"].push_back({{"primitives", {primitive}}});
    node["mesh"] = doc["meshes"].size() - 1;
    doc["nodes"].push_back(node);
    const int index = int(doc["nodes"].size() - 1);
    if (!doc.contains("scenes")) doc["scenes"] = {{{"nodes", Json::array()}}};
    doc["scenes"][0]["nodes"].push_back(index);
    return index;
  }
  std::string finish() {
    if (!bin.empty())
      doc["buffers"] = {{{"byteLength", bin.size()},
                         {"uri", "data:application/octet-stream;base64," + base64(bin)}}};
    return doc.dump();
  }
};

inline const std::string kMemoryName = "memory.gltf";

inline Result<GltfModel> importText(const std::string &text) {
  return importGltfMemory(reinterpret_cast<const std::uint8_t *>(text.data()), text.size(),
                          kMemoryName);
}

// The result must be an error: one line, starting with "FILE: ", containing `phrase`.
inline ::testing::AssertionResult failsWith(const Result<GltfModel> &r, const std::string &file,
                                            std::string_view phrase) {
  if (r.ok()) return ::testing::AssertionFailure() << file << " imported, expected an error";
  const std::string &m = r.error().message;
  if (m.rfind(file + ": ", 0) != 0)
    return ::testing::AssertionFailure() << "'" << m << "' does not start with '" << file << ": '";
  if (m.find('\n') != std::string::npos || m.find('\r') != std::string::npos)
    return ::testing::AssertionFailure() << "message has several lines: " << m;
  if (m.find(phrase) == std::string::npos)
    return ::testing::AssertionFailure() << "'" << m << "' lacks '" << phrase << "'";
  return ::testing::AssertionSuccess() << m;
}

// Four corners of the unit square in z = 0, counter-clockwise seen from +z:
//   3 --- 2
//   |     |
//   0 --- 1
inline const std::vector<float> kSquare = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};

inline glm::vec3 triangleNormal(const Mesh &mesh, std::size_t t) {
  const glm::vec3 a = mesh.vertices[mesh.indices[3 * t]].position;
  const glm::vec3 b = mesh.vertices[mesh.indices[3 * t + 1]].position;
  const glm::vec3 c = mesh.vertices[mesh.indices[3 * t + 2]].position;
  return glm::cross(b - a, c - a);
}

inline const Mesh &onlyMesh(const GltfModel &m) {
  EXPECT_EQ(m.scene.objects.size(), 1u);
  return m.scene.meshes.at(m.scene.objects.at(0).mesh.meshIndex);
}

inline void expectMatrixNear(const glm::mat4 &a, const glm::mat4 &b) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      EXPECT_NEAR(a[c][r], b[c][r], 1e-5f) << "column " << c << " row " << r;
}

// A GLB of `json` and, if not empty, a BIN chunk of `bin`, each padded as the spec asks.
inline std::vector<std::uint8_t> glb(const std::string &json,
                                     const std::vector<std::uint8_t> &bin) {
  std::string j = json;
  while (j.size() % 4) j += ' ';
  std::vector<std::uint8_t> b = bin;
  while (b.size() % 4) b.push_back(0);
  std::vector<std::uint8_t> out;
  auto u32 = [&](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(std::uint8_t(v >> (8 * i)));
  };
  u32(0x46546C67), u32(2), u32(std::uint32_t(12 + 8 + j.size() + (b.empty() ? 0 : 8 + b.size())));
  u32(std::uint32_t(j.size())), u32(0x4E4F534A);
  out.insert(out.end(), j.begin(), j.end());
  if (!b.empty()) {
    u32(std::uint32_t(b.size())), u32(0x004E4942);
    out.insert(out.end(), b.begin(), b.end());
  }
  return out;
}

// A 2×1 PNG (red, green), for the texture tests.
inline const char *kTinyPng =
    "iVBORw0KGgoAAAANSUhEUgAAAAIAAAABCAIAAAB7QOjdAAAAD0lEQVR4nGP4z8DA8J8BAAf/"
    "Af8Bf4mnAAAAAElFTkSuQmCC";

inline std::vector<std::uint8_t> fromBase64(std::string_view text) {
  std::vector<std::uint8_t> out;
  std::uint32_t bits = 0;
  int count = 0;
  for (char c : text) {
    const char *kChars = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const char *p = std::strchr(kChars, c);
    if (c == '=' || !p) break;
    bits = bits << 6 | std::uint32_t(p - kChars);
    if ((count += 6) >= 8) out.push_back(std::uint8_t(bits >> (count -= 8)));
  }
  return out;
}

} // namespace sl::gltf_test
