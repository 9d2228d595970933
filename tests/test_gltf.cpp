// The glTF importer (docs/gltf.md). Two halves: small glTF files built here in memory, with
// base64 data-URI buffers, for each rule (winding of strips and fans, sparse accessors,
// normalized texcoords, flat normals, node matrices, errors); and the public test models in
// ../shared/data/gltf, whose expected values come from their JSON and READMEs. Every error must be
// one line that names the file.
#include "io/gltf_import.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <numbers>
#include <set>

#include <fmt/format.h>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "io/scene_loader.h"

namespace sl {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

// ---- building glTF files in memory -------------------------------------------------------------

std::string base64(const std::vector<std::uint8_t> &bytes) {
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

const std::string kMemoryName = "memory.gltf";

Result<GltfModel> importText(const std::string &text) {
  return importGltfMemory(reinterpret_cast<const std::uint8_t *>(text.data()), text.size(),
                          kMemoryName);
}

// The result must be an error: one line, starting with "FILE: ", containing `phrase`.
::testing::AssertionResult failsWith(const Result<GltfModel> &r, const std::string &file,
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
const std::vector<float> kSquare = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};

glm::vec3 triangleNormal(const Mesh &mesh, std::size_t t) {
  const glm::vec3 a = mesh.vertices[mesh.indices[3 * t]].position;
  const glm::vec3 b = mesh.vertices[mesh.indices[3 * t + 1]].position;
  const glm::vec3 c = mesh.vertices[mesh.indices[3 * t + 2]].position;
  return glm::cross(b - a, c - a);
}

const Mesh &onlyMesh(const GltfModel &m) {
  EXPECT_EQ(m.scene.objects.size(), 1u);
  return m.scene.meshes.at(m.scene.objects.at(0).mesh.meshIndex);
}

// ---- triangulation -----------------------------------------------------------------------------

TEST(GltfImport, TriangleStripAlternatesWindingAsTheSpecSays) {
  // Strip 0 1 3 2 over the square: triangles (v0 v1 v2) = (0 1 3) and (v1 v3 v2) = (1 2 3),
  // both counter-clockwise.
  Builder b;
  const int pos = b.floats(kSquare, "VEC3", 3);
  const int idx = b.accessor(b.view(std::vector<std::uint16_t>{0, 1, 3, 2}), 5123, 4, "SCALAR");
  b.meshNode({{"attributes", {{"POSITION", pos}}}, {"indices", idx}, {"mode", 5}});
  Result<GltfModel> r = importText(b.finish());
  ASSERT_TRUE(r.ok()) << r.error().message;
  const Mesh &mesh = onlyMesh(*r);
  ASSERT_EQ(mesh.triangleCount(), 2u);
  for (std::size_t t = 0; t < 2; ++t)
    EXPECT_GT(triangleNormal(mesh, t).z, 0.0f) << "triangle " << t;
  EXPECT_EQ(mesh.vertices[mesh.indices[3]].position, glm::vec3(1, 0, 0)); // (i, i+2, i+1) at i = 1
  EXPECT_EQ(mesh.vertices[mesh.indices[4]].position, glm::vec3(1, 1, 0));
  EXPECT_EQ(mesh.vertices[mesh.indices[5]].position, glm::vec3(0, 1, 0));
}

TEST(GltfImport, TriangleFanKeepsWindingAroundTheFirstVertex) {
  // Fan 0 1 2 3 (non-indexed): triangles (1 2 0) and (2 3 0), counter-clockwise.
  Builder b;
  const int pos = b.floats(kSquare, "VEC3", 3);
  b.meshNode({{"attributes", {{"POSITION", pos}}}, {"mode", 6}});
  Result<GltfModel> r = importText(b.finish());
  ASSERT_TRUE(r.ok()) << r.error().message;
  const Mesh &mesh = onlyMesh(*r);
  ASSERT_EQ(mesh.triangleCount(), 2u);
  for (std::size_t t = 0; t < 2; ++t)
    EXPECT_GT(triangleNormal(mesh, t).z, 0.0f) << "triangle " << t;
  EXPECT_EQ(mesh.vertices[mesh.indices[2]].position, glm::vec3(0, 0, 0));
  EXPECT_EQ(mesh.vertices[mesh.indices[5]].position, glm::vec3(0, 0, 0));
}

TEST(GltfImport, PointsAndLinesAreSkippedWithAWarning) {
  for (int mode : {0, 1, 2, 3}) {
    Builder b;
    const int pos = b.floats(kSquare, "VEC3", 3);
    b.meshNode({{"attributes", {{"POSITION", pos}}}, {"mode", mode}});
    Result<GltfModel> r = importText(b.finish());
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_TRUE(r->scene.objects.empty()) << "mode " << mode;
    ASSERT_EQ(r->warnings.size(), 1u) << "mode " << mode;
    EXPECT_NE(r->warnings[0].find(mode == 0 ? "points" : "line"), std::string::npos)
        << r->warnings[0];
  }
}

TEST(GltfImport, IndexTypesU8U16U32AreRead) {
  for (int type : {5121, 5123, 5125}) {
    Builder b;
    const int pos = b.floats(kSquare, "VEC3", 3);
    int view = 0;
    if (type == 5121) view = b.view(std::vector<std::uint8_t>{0, 1, 2, 0, 2, 3});
    if (type == 5123) view = b.view(std::vector<std::uint16_t>{0, 1, 2, 0, 2, 3});
    if (type == 5125) view = b.view(std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3});
    const int idx = b.accessor(view, type, 6, "SCALAR");
    b.meshNode({{"attributes", {{"POSITION", pos}}}, {"indices", idx}});
    Result<GltfModel> r = importText(b.finish());
    ASSERT_TRUE(r.ok()) << r.error().message;
    const Mesh &mesh = onlyMesh(*r);
    ASSERT_EQ(mesh.triangleCount(), 2u) << "type " << type;
    EXPECT_EQ(mesh.vertices[mesh.indices[4]].position, glm::vec3(1, 1, 0)) << "type " << type;
  }
}

// ---- accessors ---------------------------------------------------------------------------------

TEST(GltfImport, SparseAccessorReplacesTheListedElements) {
  // Base square, with vertices 1 and 2 moved by a sparse substitution (u8 indices).
  Builder b;
  const int base = b.view(kSquare);
  const int sparseIndices = b.view(std::vector<std::uint8_t>{1, 2});
  const int sparseValues = b.view(std::vector<float>{5, 0, 0, 5, 5, 0});
  const int pos =
      b.accessor(base, 5126, 4, "VEC3",
                 {{"sparse",
                   {{"count", 2},
                    {"indices", {{"bufferView", sparseIndices}, {"componentType", 5121}}},
                    {"values", {{"bufferView", sparseValues}}}}}});
  const int idx =
      b.accessor(b.view(std::vector<std::uint16_t>{0, 1, 2, 0, 2, 3}), 5123, 6, "SCALAR");
  b.meshNode({{"attributes", {{"POSITION", pos}}}, {"indices", idx}});
  Result<GltfModel> r = importText(b.finish());
  ASSERT_TRUE(r.ok()) << r.error().message;
  const Mesh &mesh = onlyMesh(*r);
  ASSERT_EQ(mesh.triangleCount(), 2u);
  std::set<std::tuple<float, float, float>> positions;
  for (const Vertex &v : mesh.vertices)
    positions.insert({v.position.x, v.position.y, v.position.z});
  const std::set<std::tuple<float, float, float>> expected = {
      {0, 0, 0}, {5, 0, 0}, {5, 5, 0}, {0, 1, 0}};
  EXPECT_EQ(positions, expected);
  EXPECT_EQ(r->boundsMax, glm::vec3(5, 5, 0));
}

TEST(GltfImport, SparseAccessorWithoutBufferViewStartsFromZeros) {
  Builder b;
  const int sparseIndices = b.view(std::vector<std::uint16_t>{1, 2});
  const int sparseValues = b.view(std::vector<float>{1, 0, 0, 0, 1, 0});
  const int pos =
      b.accessor(-1, 5126, 3, "VEC3",
                 {{"sparse",
                   {{"count", 2},
                    {"indices", {{"bufferView", sparseIndices}, {"componentType", 5123}}},
                    {"values", {{"bufferView", sparseValues}}}}}});
  b.meshNode({{"attributes", {{"POSITION", pos}}}});
  Result<GltfModel> r = importText(b.finish());
  ASSERT_TRUE(r.ok()) << r.error().message;
  const Mesh &mesh = onlyMesh(*r);
  ASSERT_EQ(mesh.triangleCount(), 1u);
  EXPECT_EQ(mesh.vertices[mesh.indices[0]].position, glm::vec3(0, 0, 0));
  EXPECT_EQ(mesh.vertices[mesh.indices[1]].position, glm::vec3(1, 0, 0));
  EXPECT_EQ(mesh.vertices[mesh.indices[2]].position, glm::vec3(0, 1, 0));
}

TEST(GltfImport, SparseIndexOutOfRangeFails) {
  Builder b;
  const int sparseIndices = b.view(std::vector<std::uint16_t>{7});
  const int sparseValues = b.view(std::vector<float>{1, 0, 0});
  const int pos =
      b.accessor(-1, 5126, 3, "VEC3",
                 {{"sparse",
                   {{"count", 1},
                    {"indices", {{"bufferView", sparseIndices}, {"componentType", 5123}}},
                    {"values", {{"bufferView", sparseValues}}}}}});
  b.meshNode({{"attributes", {{"POSITION", pos}}}});
  EXPECT_TRUE(failsWith(importText(b.finish()), kMemoryName, "sparse index 7 out of range"));
}

TEST(GltfImport, NormalizedTexcoordsAreScaledToZeroOne) {
  // u8 and u16 normalized, and i8 normalized (KHR_mesh_quantization's signed form: c/127).
  struct Case {
    int type;
    std::vector<std::uint8_t> bytes;
    std::vector<glm::vec2> expected;
  };
  const std::vector<Case> cases = {
      {5121, {0, 255, 255, 0, 51, 102}, {{0, 1}, {1, 0}, {0.2f, 0.4f}}},
      {5123,
       {0, 0, 0xff, 0xff, 0xff, 0xff, 0, 0, 0x33, 0x33, 0x66, 0x66},
       {{0, 1}, {1, 0}, {0.2f, 0.4f}}},
      {5120, {0, 127, 127, 0, 0x81, 0x80}, {{0, 1}, {1, 0}, {-1, -1}}},
  };
  for (const Case &c : cases) {
    Builder b;
    const int pos = b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
    const int uv = b.accessor(b.view(c.bytes), c.type, 3, "VEC2", {{"normalized", true}});
    b.meshNode({{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", uv}}}});
    Result<GltfModel> r = importText(b.finish());
    ASSERT_TRUE(r.ok()) << r.error().message;
    const Mesh &mesh = onlyMesh(*r);
    ASSERT_EQ(mesh.triangleCount(), 1u);
    for (int k = 0; k < 3; ++k) {
      const glm::vec2 got = mesh.vertices[mesh.indices[k]].uv;
      EXPECT_NEAR(got.x, c.expected[k].x, 1e-6) << "type " << c.type << " vertex " << k;
      EXPECT_NEAR(got.y, c.expected[k].y, 1e-6) << "type " << c.type << " vertex " << k;
    }
  }
}

TEST(GltfImport, ByteStrideInterleavesAttributes) {
  // Position (12 bytes) then uv (8 bytes) per vertex: both accessors read one view, stride 20.
  std::vector<float> interleaved;
  for (int i = 0; i < 3; ++i) {
    const float p[3] = {float(i == 1), float(i == 2), 0.0f};
    interleaved.insert(interleaved.end(), p, p + 3);
    interleaved.insert(interleaved.end(), {0.25f * float(i), 0.5f});
  }
  Builder b;
  const int view = b.view(interleaved, 20);
  const int pos = b.accessor(view, 5126, 3, "VEC3");
  const int uv = b.accessor(view, 5126, 3, "VEC2", {{"byteOffset", 12}});
  b.meshNode({{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", uv}}}});
  Result<GltfModel> r = importText(b.finish());
  ASSERT_TRUE(r.ok()) << r.error().message;
  const Mesh &mesh = onlyMesh(*r);
  ASSERT_EQ(mesh.triangleCount(), 1u);
  EXPECT_EQ(mesh.vertices[mesh.indices[2]].position, glm::vec3(0, 1, 0));
  EXPECT_EQ(mesh.vertices[mesh.indices[2]].uv, glm::vec2(0.5f, 0.5f));
}

// ---- normals -----------------------------------------------------------------------------------

TEST(GltfImport, MissingNormalsBecomeFlatUnitNormals) {
  // Two triangles of a folded square sharing an edge (indexed), plus a degenerate one: each
  // triangle gets three vertices of its own with its face normal, finite and unit.
  Builder b;
  const int pos = b.floats({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 1}, "VEC3", 3);
  const int idx =
      b.accessor(b.view(std::vector<std::uint16_t>{0, 1, 2, 0, 2, 3, 1, 1, 1}), 5123, 9, "SCALAR");
  b.meshNode({{"attributes", {{"POSITION", pos}}}, {"indices", idx}});
  Result<GltfModel> r = importText(b.finish());
  ASSERT_TRUE(r.ok()) << r.error().message;
  const Mesh &mesh = onlyMesh(*r);
  ASSERT_EQ(mesh.triangleCount(), 3u);
  ASSERT_EQ(mesh.vertices.size(), 9u);
  for (std::size_t t = 0; t < 3; ++t) {
    const glm::vec3 n = mesh.vertices[mesh.indices[3 * t]].normal;
    for (int k = 1; k < 3; ++k) EXPECT_EQ(mesh.vertices[mesh.indices[3 * t + k]].normal, n);
    EXPECT_NEAR(glm::length(n), 1.0f, 1e-6f) << "triangle " << t;
    if (t < 2) {
      const glm::vec3 face = glm::normalize(triangleNormal(mesh, t));
      EXPECT_NEAR(glm::dot(n, face), 1.0f, 1e-6f) << "triangle " << t;
    }
  }
  EXPECT_EQ(mesh.vertices[mesh.indices[0]].normal, glm::vec3(0, 0, 1));
}

TEST(GltfImport, ZeroAndNanNormalsAreReplacedByTheFaceNormal) {
  Builder b;
  const int pos = b.floats(kSquare, "VEC3", 3);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const int nrm = b.floats({0, 0, 2, 0, 0, 0, nan, 0, 0, 0, 0, 1}, "VEC3", 3);
  const int idx =
      b.accessor(b.view(std::vector<std::uint16_t>{0, 1, 2, 0, 2, 3}), 5123, 6, "SCALAR");
  b.meshNode({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}}, {"indices", idx}});
  Result<GltfModel> r = importText(b.finish());
  ASSERT_TRUE(r.ok()) << r.error().message;
  const Mesh &mesh = onlyMesh(*r);
  ASSERT_EQ(mesh.triangleCount(), 2u);
  for (std::uint32_t i : mesh.indices) {
    const glm::vec3 n = mesh.vertices[i].normal;
    EXPECT_TRUE(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z));
    EXPECT_NEAR(n.z, 1.0f, 1e-6f); // the file's (0,0,2) normalised, or the face normal +z
  }
}

// ---- nodes -------------------------------------------------------------------------------------

void expectMatrixNear(const glm::mat4 &a, const glm::mat4 &b) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      EXPECT_NEAR(a[c][r], b[c][r], 1e-5f) << "column " << c << " row " << r;
}

TEST(GltfImport, MirroringNodeMatrixReachesObjectParent) {
  Builder b;
  const int pos = b.floats(kSquare, "VEC3", 3);
  // Column-major: x mirrored, then translated by (1, 2, 3).
  b.meshNode({{"attributes", {{"POSITION", pos}}}, {"mode", 6}},
             {{"matrix", {-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1, 2, 3, 1}}});
  Result<GltfModel> r = importText(b.finish());
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->scene.objects.size(), 1u);
  const Object &o = r->scene.objects[0];
  glm::mat4 expected = glm::translate(glm::mat4(1.0f), glm::vec3(1, 2, 3));
  expected = glm::scale(expected, glm::vec3(-1, 1, 1));
  expectMatrixNear(o.parent, expected);
  EXPECT_LT(glm::determinant(glm::mat3(o.parent)), 0.0f);
  EXPECT_EQ(o.transform.position, glm::vec3(0.0f));
  EXPECT_EQ(o.transform.rotationDegrees, glm::vec3(0.0f));
  EXPECT_EQ(o.transform.scale, glm::vec3(1.0f));
  EXPECT_EQ(o.mesh.type, MeshType::Triangles);
  // World-space bounds: x in [1 - 1, 1 - 0], y in [2, 3], z = 3.
  EXPECT_EQ(r->boundsMin, glm::vec3(0, 2, 3));
  EXPECT_EQ(r->boundsMax, glm::vec3(1, 3, 3));
}

TEST(GltfImport, HierarchyMultipliesTrsDown) {
  // Parent: translate (0, 0, -5), rotate 90° about y. Child: scale 2, translate (1, 0, 0).
  Builder b;
  const int pos = b.floats(kSquare, "VEC3", 3);
  const int child =
      b.meshNode({{"attributes", {{"POSITION", pos}}}, {"mode", 6}},
                 {{"name", "wheel"}, {"translation", {1, 0, 0}}, {"scale", {2, 2, 2}}});
  b.doc["scenes"][0]["nodes"] = Json::array();
  const double s = std::sqrt(0.5);
  b.doc["nodes"].push_back(
      {{"children", {child}}, {"translation", {0, 0, -5}}, {"rotation", {0, s, 0, s}}});
  b.doc["scenes"][0]["nodes"].push_back(b.doc["nodes"].size() - 1);
  Result<GltfModel> r = importText(b.finish());
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->scene.objects.size(), 1u);
  glm::mat4 expected = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, -5));
  expected = glm::rotate(expected, glm::radians(90.0f), glm::vec3(0, 1, 0));
  expected = glm::translate(expected, glm::vec3(1, 0, 0));
  expected = glm::scale(expected, glm::vec3(2.0f));
  expectMatrixNear(r->scene.objects[0].parent, expected);
  EXPECT_EQ(r->scene.objects[0].name, "wheel/primitive 0");
}

TEST(GltfImport, NodeCycleFails) {
  Builder b;
  b.doc["nodes"] = {{{"children", {1}}}, {{"children", {0}}}};
  b.doc["scenes"] = {{{"nodes", {0}}}};
  EXPECT_TRUE(failsWith(importText(b.finish()), kMemoryName, "cycle"));
}

TEST(GltfImport, NodeWithTwoParentsFails) {
  Builder b;
  b.doc["nodes"] = {{{"children", {2}}}, {{"children", {2}}}, Json::object()};
  b.doc["scenes"] = {{{"nodes", {0, 1}}}};
  EXPECT_TRUE(failsWith(importText(b.finish()), kMemoryName, "two parents"));
}

TEST(GltfImport, ZeroScaleNodeIsSkippedWithAWarning) {
  Builder b;
  const int pos = b.floats(kSquare, "VEC3", 3);
  b.meshNode({{"attributes", {{"POSITION", pos}}}, {"mode", 6}}, {{"scale", {0, 1, 1}}});
  Result<GltfModel> r = importText(b.finish());
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_TRUE(r->scene.objects.empty());
  ASSERT_FALSE(r->warnings.empty());
  EXPECT_NE(r->warnings[0].find("singular"), std::string::npos) << r->warnings[0];
}

TEST(GltfImport, FileWithoutScenesFails) {
  Builder b;
  b.doc["nodes"] = {Json::object()};
  EXPECT_TRUE(failsWith(importText(b.finish()), kMemoryName, "no scenes"));
}

// ---- errors in the data ------------------------------------------------------------------------

TEST(GltfImport, IndexOutOfRangeFails) {
  Builder b;
  const int pos = b.floats(kSquare, "VEC3", 3);
  const int idx = b.accessor(b.view(std::vector<std::uint16_t>{0, 1, 9}), 5123, 3, "SCALAR");
  b.meshNode({{"attributes", {{"POSITION", pos}}}, {"indices", idx}});
  EXPECT_TRUE(failsWith(importText(b.finish()), kMemoryName,
                        "index 9 (element 2) out of range (4 vertices)"));
}

TEST(GltfImport, TruncatedBufferFails) {
  // The data URI holds fewer bytes than byteLength says.
  Builder b;
  const int pos = b.floats(kSquare, "VEC3", 3);
  b.meshNode({{"attributes", {{"POSITION", pos}}}});
  std::string text = b.finish();
  Json doc = Json::parse(text);
  doc["buffers"][0]["byteLength"] = b.bin.size() + 4;
  EXPECT_TRUE(failsWith(importText(doc.dump()), kMemoryName, "byteLength"));
}

TEST(GltfImport, AccessorPastItsBufferViewFails) {
  Builder b;
  const int view = b.view(kSquare);
  const int pos = b.accessor(view, 5126, 5, "VEC3"); // 5 vertices in a view of 4
  b.meshNode({{"attributes", {{"POSITION", pos}}}});
  EXPECT_TRUE(failsWith(importText(b.finish()), kMemoryName, "do not fit in bufferView 0"));
}

TEST(GltfImport, NonFinitePositionFails) {
  Builder b;
  const float inf = std::numeric_limits<float>::infinity();
  const int pos = b.floats({0, 0, 0, inf, 0, 0, 0, 1, 0}, "VEC3", 3);
  b.meshNode({{"attributes", {{"POSITION", pos}}}});
  EXPECT_TRUE(failsWith(importText(b.finish()), kMemoryName, "vertex 1 is not finite"));
}

TEST(GltfImport, WrongTypesAreErrorsWithTheirPath) {
  const std::vector<std::pair<Json, std::string>> cases = {
      {{{"asset", {{"version", "2.0"}}}, {"scene", "0"}}, "scene: must be an integer"},
      {{{"asset", {{"version", "2.0"}}}, {"nodes", {{{"name", 3}}}}},
       "nodes[0].name: must be a string"},
      {{{"asset", {{"version", "2.0"}}}, {"nodes", {{{"rotation", {0, 0, 0}}}}}},
       "nodes[0].rotation: must have 4 numbers"},
      {{{"asset", {{"version", "2.0"}}},
        {"nodes", {{{"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0}}}}}},
       "nodes[0].matrix: must be affine"},
      {{{"asset", {{"version", "1.0"}}}}, "asset.version"},
      {{{"nodes", Json::array()}}, "asset: is required"},
      {{{"asset", {{"version", "2.0"}}}, {"extensionsRequired", {"KHR_draco_mesh_compression"}}},
       "'KHR_draco_mesh_compression', which is not supported"},
  };
  for (const auto &[doc, phrase] : cases)
    EXPECT_TRUE(failsWith(importText(doc.dump()), kMemoryName, phrase));
}

TEST(GltfImport, JsonErrorsAreOneLine) {
  EXPECT_TRUE(failsWith(importText("{\n  \"asset\": {\n    \"version\": \"2.0\",\n  }\n}"),
                        kMemoryName, "invalid JSON"));
  EXPECT_TRUE(failsWith(importText(std::string(100, '[') + std::string(100, ']')), kMemoryName,
                        "nested deeper"));
  EXPECT_TRUE(failsWith(importText(""), kMemoryName, "empty"));
}

TEST(GltfImport, RelativeUriIsRefusedInMemory) {
  Builder b;
  b.doc["buffers"] = {{{"byteLength", 4}, {"uri", "model.bin"}}};
  EXPECT_TRUE(failsWith(importText(b.doc.dump()), kMemoryName, "'model.bin' is a relative URI"));
}

// ---- GLB ---------------------------------------------------------------------------------------

std::vector<std::uint8_t> glb(const std::string &json, const std::vector<std::uint8_t> &bin) {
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

TEST(GltfImport, GlbInMemoryReadsItsBinaryChunk) {
  Builder b;
  const int pos = b.floats(kSquare, "VEC3", 3);
  b.meshNode({{"attributes", {{"POSITION", pos}}}, {"mode", 6}});
  b.doc["buffers"] = {{{"byteLength", b.bin.size()}}};
  const std::vector<std::uint8_t> bytes = glb(b.doc.dump(), b.bin);
  Result<GltfModel> r = importGltfMemory(bytes.data(), bytes.size(), "memory.glb");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(onlyMesh(*r).triangleCount(), 2u);
  // Every truncation is an error, never a crash.
  for (std::size_t size = 0; size < bytes.size(); size += 7)
    EXPECT_FALSE(importGltfMemory(bytes.data(), size, "memory.glb").ok()) << size << " bytes";
}

TEST(GltfImport, GlbWithoutItsBinaryChunkFails) {
  Builder b;
  b.doc["buffers"] = {{{"byteLength", 48}}};
  const std::vector<std::uint8_t> bytes = glb(b.doc.dump(), {});
  EXPECT_TRUE(failsWith(importGltfMemory(bytes.data(), bytes.size(), "memory.glb"), "memory.glb",
                        "GLB binary chunk"));
}

// ---- materials, lights, cameras ----------------------------------------------------------------

TEST(GltfImport, MaterialsMapMetallicRoughnessOntoPhong) {
  Builder b;
  const int pos = b.floats(kSquare, "VEC3", 3);
  b.doc["materials"] = {
      {{"name", "plastic"},
       {"pbrMetallicRoughness",
        {{"baseColorFactor", {0.5, 0.25, 1, 1}},
         {"metallicFactor", 0.0},
         {"roughnessFactor", 0.5}}},
       {"emissiveFactor", {1, 0.5, 0}},
       {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 4}}}}}},
      {{"pbrMetallicRoughness",
        {{"baseColorFactor", {0.5, 0.5, 0.5, 1}},
         {"metallicFactor", 1.0},
         {"roughnessFactor", 1.0}}},
       {"extensions",
        {{"KHR_materials_specular",
          {{"specularFactor", 0.5}, {"specularColorFactor", {1, 0, 0}}}}}}},
  };
  b.meshNode({{"attributes", {{"POSITION", pos}}}, {"mode", 6}, {"material", 0}});
  b.meshNode({{"attributes", {{"POSITION", pos}}}, {"mode", 6}, {"material", 1}});
  b.meshNode({{"attributes", {{"POSITION", pos}}}, {"mode", 6}});
  Result<GltfModel> r = importText(b.finish());
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->scene.materials.size(), 3u); // two, and the default for the third primitive
  const Material &m0 = r->scene.materials[0];
  EXPECT_EQ(m0.name, "plastic");
  EXPECT_EQ(m0.diffuse, glm::vec3(0.5f, 0.25f, 1.0f));
  EXPECT_EQ(m0.ambient, m0.diffuse);
  EXPECT_NEAR(m0.specular.x, 0.04f, 1e-6f);                // dielectric: 0.04
  EXPECT_NEAR(m0.shininess, 2.0f / 0.0625f - 2.0f, 1e-3f); // 2/r⁴ − 2 at r = 0.5
  EXPECT_EQ(m0.specularModel, SpecularModel::Blinn);
  EXPECT_EQ(m0.emissive, glm::vec3(4.0f, 2.0f, 0.0f));
  const Material &m1 = r->scene.materials[1];
  EXPECT_EQ(m1.name, "material 1");
  EXPECT_EQ(m1.specular, glm::vec3(0.5f, 0.0f, 0.0f)); // KHR_materials_specular wins
  EXPECT_FLOAT_EQ(m1.shininess, 1.0f);                 // r = 1: the lower clamp
  const Material &fallback = r->scene.materials[2];
  EXPECT_EQ(fallback.diffuse, glm::vec3(1.0f)); // glTF's default material: white, metallic
  EXPECT_EQ(fallback.specular, glm::vec3(1.0f));
  EXPECT_EQ(r->scene.objects[2].material, 2u);
}

TEST(GltfImport, LightsAreConvertedAndPlacedByTheirNodes) {
  Builder b;
  const double pi = std::numbers::pi;
  b.doc["extensions"]["KHR_lights_punctual"]["lights"] = {
      {{"type", "point"}, {"color", {1, 0.5, 0}}, {"intensity", 2}, {"range", 10}},
      {{"type", "spot"},
       {"name", "torch"},
       {"spot", {{"innerConeAngle", 0}, {"outerConeAngle", pi / 4}}}},
      {{"type", "directional"}, {"intensity", 3}},
  };
  const double s = std::sqrt(0.5);
  b.doc["nodes"] = {
      {{"translation", {1, 2, 3}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}},
      {{"translation", {0, 4, 0}},
       {"rotation", {-s, 0, 0, s}}, // −Z turned to −Y
       {"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}},
      {{"extensions", {{"KHR_lights_punctual", {{"light", 2}}}}}},
  };
  b.doc["scenes"] = {{{"nodes", {0, 1, 2}}}};
  Result<GltfModel> r = importText(b.finish());
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->scene.lights.size(), 3u);
  const Light &point = r->scene.lights[0];
  EXPECT_EQ(point.type, LightType::Point);
  EXPECT_EQ(point.position, glm::vec3(1, 2, 3));
  EXPECT_EQ(point.diffuse, glm::vec3(2, 1, 0));
  EXPECT_EQ(point.specular, point.diffuse);
  EXPECT_EQ(point.ambient, glm::vec3(0.0f));
  EXPECT_EQ(point.attenuation, glm::vec3(0, 0, 1));
  EXPECT_EQ(point.name, "light 0");
  const Light &spot = r->scene.lights[1];
  EXPECT_EQ(spot.type, LightType::Spot);
  EXPECT_EQ(spot.name, "torch");
  EXPECT_NEAR(spot.cutoffDegrees, 45.0f, 1e-4f);
  EXPECT_NEAR(spot.direction.y, -1.0f, 1e-6f);
  // The exponent matches glTF's falloff halfway between the cones (22.5°).
  const double mid = pi / 8, t = (std::cos(mid) - std::cos(pi / 4)) / (1 - std::cos(pi / 4));
  EXPECT_NEAR(std::pow(std::cos(mid), double(spot.exponent)), t * t, 1e-5);
  const Light &sun = r->scene.lights[2];
  EXPECT_EQ(sun.type, LightType::Directional);
  EXPECT_EQ(sun.direction, glm::vec3(0, 0, -1));
  EXPECT_EQ(sun.diffuse, glm::vec3(3.0f));
}

TEST(GltfImport, InfinitePerspectiveGetsAFarPlaneBeyondTheModel) {
  Builder b;
  const int pos = b.floats(kSquare, "VEC3", 3);
  b.meshNode({{"attributes", {{"POSITION", pos}}}, {"mode", 6}});
  b.doc["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 1.0}, {"znear", 0.5}}}}};
  b.doc["nodes"].push_back({{"camera", 0}, {"translation", {0, 0, 10}}});
  b.doc["scenes"][0]["nodes"].push_back(1);
  Result<GltfModel> r = importText(b.finish());
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->cameras.size(), 1u);
  const Camera &c = r->cameras[0];
  EXPECT_NEAR(c.fovYDegrees, 57.29578f, 1e-3f);
  EXPECT_FLOAT_EQ(c.nearPlane, 0.5f);
  EXPECT_NEAR(c.farPlane, 1.1f * std::sqrt(2.0f + 100.0f), 1e-4f); // farthest corner (1, 1, 0)
  EXPECT_EQ(c.target, glm::vec3(0, 0, 9));
}

// A 2×1 PNG (red, green), for the texture tests.
const char *kTinyPng = "iVBORw0KGgoAAAANSUhEUgAAAAIAAAABCAIAAAB7QOjdAAAAD0lEQVR4nGP4z8DA8J8BAAf/"
                       "Af8Bf4mnAAAAAElFTkSuQmCC";

TEST(GltfImport, TexturesReadSamplerAndTransform) {
  Builder b;
  const int pos = b.floats(kSquare, "VEC3", 3);
  const int uv0 = b.floats({0, 0, 1, 0, 1, 1, 0, 1}, "VEC2", 2);
  const int uv1 = b.floats({0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f}, "VEC2", 2);
  b.doc["images"] = {{{"uri", std::string("data:image/png;base64,") + kTinyPng}}};
  b.doc["samplers"] = {{{"wrapS", 33648}, {"wrapT", 33071}, {"minFilter", 9728}}};
  b.doc["textures"] = {{{"source", 0}, {"sampler", 0}}, {{"source", 0}}};
  b.doc["materials"] = {
      {{"pbrMetallicRoughness",
        {{"baseColorTexture",
          {{"index", 0},
           {"extensions",
            {{"KHR_texture_transform",
              {{"offset", {0.25, 0.5}},
               {"rotation", 0.5},
               {"scale", {2, 3}},
               {"texCoord", 1}}}}}}}}}},
      {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 1}}}}}},
  };
  b.meshNode({{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", uv0}, {"TEXCOORD_1", uv1}}},
              {"mode", 6},
              {"material", 0}});
  b.meshNode({{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", uv0}, {"TEXCOORD_1", uv1}}},
              {"mode", 6},
              {"material", 1}});
  Result<GltfModel> r = importText(b.finish());
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->scene.images.size(), 1u); // decoded once for both materials
  EXPECT_EQ(r->scene.images[0].width, 2u);
  EXPECT_EQ(r->scene.images[0].height, 1u);
  ASSERT_TRUE(r->scene.materials[0].texture.has_value());
  const TextureRef &t = *r->scene.materials[0].texture;
  EXPECT_EQ(t.image, 0u);
  EXPECT_EQ(t.wrap[0], WrapMode::Mirror);
  EXPECT_EQ(t.wrap[1], WrapMode::Clamp);
  EXPECT_EQ(t.filter, TextureFilter::Nearest);
  EXPECT_EQ(t.offset, glm::vec2(0.25f, 0.5f));
  EXPECT_EQ(t.scale, glm::vec2(2.0f, 3.0f));
  EXPECT_FLOAT_EQ(t.rotation, 0.5f);
  const TextureRef &plain = *r->scene.materials[1].texture;
  EXPECT_EQ(plain.wrap[0], WrapMode::Repeat);
  EXPECT_EQ(plain.filter, TextureFilter::Trilinear);
  // texCoord 1 picks TEXCOORD_1 for the first material's primitive only.
  const Mesh &first = r->scene.meshes[r->scene.objects[0].mesh.meshIndex];
  const Mesh &second = r->scene.meshes[r->scene.objects[1].mesh.meshIndex];
  for (const Vertex &v : first.vertices) EXPECT_EQ(v.uv, glm::vec2(0.5f));
  EXPECT_NE(second.vertices[0].uv, glm::vec2(0.5f));
}

std::vector<std::uint8_t> fromBase64(std::string_view text) {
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

TEST(GltfImport, ImagesSharingABufferViewAreDecodedOnce) {
  Builder b;
  const int pos = b.floats(kSquare, "VEC3", 3);
  const int png = b.view(fromBase64(kTinyPng));
  b.doc["images"] = {{{"bufferView", png}, {"mimeType", "image/png"}},
                     {{"bufferView", png}, {"mimeType", "image/png"}}};
  b.doc["textures"] = {{{"source", 0}}, {{"source", 1}}};
  b.doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}},
                        {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 1}}}}}}};
  b.meshNode({{"attributes", {{"POSITION", pos}}}, {"mode", 6}, {"material", 0}});
  Result<GltfModel> r = importText(b.finish());
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->scene.images.size(), 1u);
  EXPECT_EQ(r->scene.images[0].width, 2u);
  EXPECT_EQ(r->scene.materials[1].texture->image, 0u);
}

TEST(GltfImport, InstancingIsBounded) {
  // 20,000 flat-shaded triangles (60,000 vertices) under 1,200 nodes: more than
  // kMaxInstancedVertices, from a file of a few kilobytes.
  Builder b;
  const int pos = b.accessor(-1, 5126, 60000, "VEC3");
  b.doc["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", pos}}}}}}}};
  b.doc["scenes"] = {{{"nodes", Json::array()}}};
  for (int i = 0; i < 1200; ++i) {
    b.doc["nodes"].push_back({{"mesh", 0}});
    b.doc["scenes"][0]["nodes"].push_back(i);
  }
  EXPECT_TRUE(failsWith(importText(b.finish()), kMemoryName, "counted per instance"));
}

TEST(GltfImport, MissingImageFileIsAnErrorNamingIt) {
  const fs::path dir = fs::path(SHADELAB_TEST_OUTPUT_DIR) / "gltf";
  fs::create_directories(dir);
  Builder b;
  const int pos = b.floats(kSquare, "VEC3", 3);
  b.doc["images"] = {{{"uri", "missing%20texture.png"}}};
  b.doc["textures"] = {{{"source", 0}}};
  b.doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
  b.meshNode({{"attributes", {{"POSITION", pos}}}, {"mode", 6}, {"material", 0}});
  const fs::path file = dir / "missing-image.gltf";
  std::ofstream(file) << b.finish();
  EXPECT_TRUE(failsWith(importGltf(file), file.string(), "missing texture.png"));
}

// ---- the public test models --------------------------------------------------------------------

const fs::path kData = fs::path(SHADELAB_SHARED_DATA_DIR) / "gltf";

#define REQUIRE_DATA()                                                                             \
  if (!fs::is_directory(kData)) GTEST_SKIP() << "no glTF test data at " << kData

Json glbJson(const fs::path &file) {
  std::ifstream in(file, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::uint32_t length;
  std::memcpy(&length, bytes.data() + 12, 4);
  return Json::parse(bytes.begin() + 20, bytes.begin() + 20 + length);
}

Json gltfJson(const fs::path &file) { return Json::parse(std::ifstream(file)); }

std::size_t triangleTotal(const GltfModel &m) {
  std::size_t n = 0;
  for (const Object &o : m.scene.objects) n += m.scene.meshes[o.mesh.meshIndex].triangleCount();
  return n;
}

TEST(GltfModels, BoxTexturedIsTheSameInAllThreeForms) {
  REQUIRE_DATA();
  const fs::path files[] = {kData / "assimp/BoxTextured-glTF/BoxTextured.gltf",
                            kData / "assimp/BoxTextured-glTF-Binary/BoxTextured.glb",
                            kData / "assimp/BoxTextured-glTF-Embedded/BoxTextured.gltf"};
  std::vector<GltfModel> models;
  for (const fs::path &f : files) {
    Result<GltfModel> r = importGltf(f);
    ASSERT_TRUE(r.ok()) << r.error().message;
    models.push_back(std::move(*r));
  }
  for (const GltfModel &m : models) {
    ASSERT_EQ(m.scene.objects.size(), 1u);
    EXPECT_EQ(triangleTotal(m), 12u);
    ASSERT_EQ(m.scene.materials.size(), 1u);
    ASSERT_TRUE(m.scene.materials[0].texture.has_value());
    ASSERT_EQ(m.scene.images.size(), 1u);
    EXPECT_GT(m.scene.images[0].width, 0u);
    EXPECT_EQ(m.scene.images[0].width, models[0].scene.images[0].width);
    EXPECT_EQ(m.scene.images[0].height, models[0].scene.images[0].height);
    EXPECT_EQ(m.scene.images[0].bytes, models[0].scene.images[0].bytes);
    const Mesh &mesh = m.scene.meshes[m.scene.objects[0].mesh.meshIndex];
    const Mesh &first = models[0].scene.meshes[models[0].scene.objects[0].mesh.meshIndex];
    ASSERT_EQ(mesh.vertices.size(), first.vertices.size());
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      EXPECT_EQ(mesh.vertices[i].position, first.vertices[i].position);
      EXPECT_EQ(mesh.vertices[i].uv, first.vertices[i].uv);
    }
    EXPECT_EQ(m.boundsMin, glm::vec3(-0.5f));
    EXPECT_EQ(m.boundsMax, glm::vec3(0.5f));
    expectMatrixNear(m.scene.objects[0].parent, models[0].scene.objects[0].parent);
  }
}

TEST(GltfModels, CylinderEngineCountsMatchItsJson) {
  REQUIRE_DATA();
  const fs::path file = kData / "assimp/2CylinderEngine-glTF-Binary/2CylinderEngine.glb";
  const Json j = glbJson(file);
  // Expected: every instance of every mesh in the default scene's trees, one object per
  // triangle primitive, indices.count / 3 triangles each.
  std::size_t objects = 0, triangles = 0;
  std::function<void(std::size_t)> visit = [&](std::size_t n) {
    const Json &node = j["nodes"][n];
    if (node.contains("mesh"))
      for (const Json &p : j["meshes"][node["mesh"].get<std::size_t>()]["primitives"]) {
        if (p.value("mode", 4) != 4) continue;
        ++objects;
        triangles +=
            j["accessors"][p["indices"].get<std::size_t>()]["count"].get<std::size_t>() / 3;
      }
    for (const Json &c : node.value("children", Json::array())) visit(c.get<std::size_t>());
  };
  for (const Json &root : j["scenes"][j.value("scene", 0)]["nodes"]) visit(root.get<std::size_t>());
  Result<GltfModel> r = importGltf(file);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_GT(objects, 100u);
  EXPECT_EQ(r->scene.objects.size(), objects);
  EXPECT_EQ(triangleTotal(*r), triangles);
  EXPECT_EQ(r->scene.materials.size(), j["materials"].size());
  EXPECT_EQ(r->cameras.size(), 1u);
  for (const Object &o : r->scene.objects) EXPECT_EQ(o.mesh.type, MeshType::Triangles);
}

TEST(GltfModels, PrimitiveModesGiveTheReadmesTriangles) {
  REQUIRE_DATA();
  // Mesh_PrimitiveMode/README.md: 00/07 points, 01/08 lines, 02/09 line loop, 03/10 line strip,
  // 04/11 triangle strip, 05/12 triangle fan, 06/13/14/15 triangles; the triangle ones draw one
  // square (2 triangles) facing +z.
  constexpr int kModes[16] = {0, 1, 2, 3, 5, 6, 4, 0, 1, 2, 3, 5, 6, 4, 4, 4};
  for (int i = 0; i <= 15; ++i) {
    const fs::path file =
        kData /
        fmt::format("assimp/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_{:02}.gltf",
                    i);
    Result<GltfModel> r = importGltf(file);
    ASSERT_TRUE(r.ok()) << r.error().message;
    const int mode = kModes[i];
    if (mode < 4) {
      EXPECT_TRUE(r->scene.objects.empty()) << file;
      ASSERT_EQ(r->warnings.size(), 1u) << file;
      EXPECT_NE(r->warnings[0].find(mode == 0 ? "points" : "line"), std::string::npos)
          << r->warnings[0];
      continue;
    }
    EXPECT_TRUE(r->warnings.empty()) << file;
    ASSERT_EQ(r->scene.objects.size(), 1u) << file;
    EXPECT_EQ(triangleTotal(*r), 2u) << file;
    const Mesh &mesh = r->scene.meshes[r->scene.objects[0].mesh.meshIndex];
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t)
      EXPECT_GT(triangleNormal(mesh, t).z, 0.0f) << file << " triangle " << t;
  }
}

TEST(GltfModels, CamerasReadBothProjections) {
  REQUIRE_DATA();
  Result<GltfModel> r = importGltf(kData / "assimp/cameras/Cameras.gltf");
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->cameras.size(), 2u);
  const Camera &p = r->cameras[0];
  EXPECT_FALSE(p.orthographic);
  EXPECT_NEAR(p.fovYDegrees, 0.7f * 180.0f / std::numbers::pi_v<float>, 1e-4f);
  EXPECT_FLOAT_EQ(p.nearPlane, 0.01f);
  EXPECT_FLOAT_EQ(p.farPlane, 100.0f);
  EXPECT_EQ(p.position, glm::vec3(0.5f, 0.5f, 3.0f));
  EXPECT_EQ(p.target, glm::vec3(0.5f, 0.5f, 2.0f));
  EXPECT_EQ(p.up, glm::vec3(0, 1, 0));
  const Camera &o = r->cameras[1];
  EXPECT_TRUE(o.orthographic);
  EXPECT_FLOAT_EQ(o.orthoHeight, 2.0f);
  EXPECT_FLOAT_EQ(o.nearPlane, 0.01f);
  EXPECT_FLOAT_EQ(o.farPlane, 100.0f);
  EXPECT_EQ(o.position, glm::vec3(0.5f, 0.5f, 3.0f));
}

TEST(GltfModels, TextureTransformsAreRead) {
  REQUIRE_DATA();
  const fs::path file = kData / "assimp/textureTransform/TextureTransformTest.gltf";
  const Json j = gltfJson(file);
  Result<GltfModel> r = importGltf(file);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->scene.materials.size(), j["materials"].size());
  EXPECT_EQ(r->scene.images.size(), j["images"].size()); // each used image decoded once
  for (std::size_t i = 0; i < j["materials"].size(); ++i) {
    const Json &info = j["materials"][i]["pbrMetallicRoughness"]["baseColorTexture"];
    const Json t =
        info.value("extensions", Json::object()).value("KHR_texture_transform", Json::object());
    const Material &m = r->scene.materials[i];
    EXPECT_EQ(m.name, j["materials"][i]["name"].get<std::string>());
    ASSERT_TRUE(m.texture.has_value()) << m.name;
    const Json offset = t.value("offset", Json{0.0, 0.0}), scale = t.value("scale", Json{1.0, 1.0});
    EXPECT_FLOAT_EQ(m.texture->offset.x, offset[0].get<float>()) << m.name;
    EXPECT_FLOAT_EQ(m.texture->offset.y, offset[1].get<float>()) << m.name;
    EXPECT_FLOAT_EQ(m.texture->scale.x, scale[0].get<float>()) << m.name;
    EXPECT_FLOAT_EQ(m.texture->scale.y, scale[1].get<float>()) << m.name;
    EXPECT_FLOAT_EQ(m.texture->rotation, t.value("rotation", 0.0f)) << m.name;
  }
  const TextureRef &all = *r->scene.materials[5].texture; // "All": sampler 0, clamp + linear
  EXPECT_EQ(all.offset, glm::vec2(-0.2f, -0.1f));
  EXPECT_FLOAT_EQ(all.rotation, 0.3f);
  EXPECT_EQ(all.wrap[0], WrapMode::Clamp);
  EXPECT_EQ(all.filter, TextureFilter::Linear);
}

// Each malformed file, and a phrase its error must contain.
const std::pair<const char *, const char *> kMalformed[] = {
    {"assimp/IndexOutOfRange/IndexOutOfRange.gltf",
     "index 255 (element 0) out of range (24 vertices)"},
    {"assimp/IndexOutOfRange/AllIndicesOutOfRange.gltf", "out of range (24 vertices)"},
    {"assimp/MissingBin/BoxTextured.gltf", "BoxTextured0.bin"},
    {"assimp/RecursiveNodes/RecursiveNodes.gltf", "cycle"},
    {"assimp/wrongTypes/badArray.gltf", "meshes[0].primitives: must be an array"},
    {"assimp/wrongTypes/badExtension.gltf", "KHR_texture_transform: must be an object"},
    {"assimp/wrongTypes/badNumber.gltf", "normalTexture.scale: must be a number"},
    {"assimp/wrongTypes/badObject.gltf", "pbrMetallicRoughness: must be an object"},
    {"assimp/wrongTypes/badString.gltf", "scenes[0].name: must be a string"},
    {"assimp/wrongTypes/badUint.gltf", "baseColorTexture.index: must be ≥ 0, got -1"},
    {"assimp/SchemaFailures/sceneWrongType.gltf", "scene: must be an integer"},
    {"assimp/TestNoRootNode/NoScene.gltf", "scene: index 0 out of range"},
    {"assimp/TestNoRootNode/SceneWithoutNodes.gltf", "no nodes"},
    {"assimp/IncorrectVertexArrays/Cube.gltf", "out of range of buffer 0 (514 bytes)"},
    {"tinygltf/models/BoundsChecking/integer-out-of-bounds.gltf", "byteLength: must be an integer"},
    {"tinygltf/models/BoundsChecking/invalid-buffer-index.gltf", "buffer: index 1 out of range"},
    {"tinygltf/models/BoundsChecking/invalid-buffer-view-index.gltf", "out of range"},
    {"tinygltf/models/BoundsChecking/invalid-primitive-indices.gltf", "out of range"},
};

TEST(GltfModels, MalformedFilesGiveOneLineErrorsNamingTheFile) {
  REQUIRE_DATA();
  for (const auto &[name, phrase] : kMalformed) {
    const fs::path file = kData / name;
    ASSERT_TRUE(fs::exists(file)) << file;
    EXPECT_TRUE(failsWith(importGltf(file), file.string(), phrase));
  }
}

TEST(GltfModels, EveryValidFileImports) {
  REQUIRE_DATA();
  std::set<fs::path> malformed;
  for (const auto &[name, phrase] : kMalformed) malformed.insert(kData / name);
  int imported = 0;
  for (const fs::directory_entry &e : fs::recursive_directory_iterator(kData)) {
    const std::string ext = e.path().extension().string();
    if ((ext != ".gltf" && ext != ".glb") || malformed.count(e.path())) continue;
    Result<GltfModel> r = importGltf(e.path());
    EXPECT_TRUE(r.ok()) << r.error().message;
    if (!r) continue;
    ++imported;
    for (const std::string &w : r->warnings) EXPECT_EQ(w.find('\n'), std::string::npos) << w;
    for (const Object &o : r->scene.objects) {
      const Mesh &mesh = r->scene.meshes.at(o.mesh.meshIndex);
      for (const Vertex &v : mesh.vertices) {
        ASSERT_NEAR(glm::length(v.normal), 1.0f, 1e-4f) << e.path();
        ASSERT_TRUE(std::isfinite(v.uv.x) && std::isfinite(v.uv.y)) << e.path();
      }
      for (std::uint32_t i : mesh.indices) ASSERT_LT(i, mesh.vertices.size()) << e.path();
      ASSERT_LT(o.material, r->scene.materials.size()) << e.path();
    }
  }
  EXPECT_GE(imported, 25);
}

// ---- fuzz regressions --------------------------------------------------------------------------

// Inputs the fuzz targets (fuzz/) once crashed on, or that guard a limit: each must import or
// fail with a one-line error, never crash. gltf/ feeds importGltfMemory, scene/ parseScene.
TEST(FuzzRegressions, EveryInputFailsOrSucceedsCleanly) {
  const fs::path dir = fs::path(SHADELAB_SOURCE_DIR) / "tests/fuzz-regressions";
  int count = 0;
  for (const fs::directory_entry &e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file() || e.path().filename() == "README.md") continue;
    std::ifstream in(e.path(), std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string kind = e.path().parent_path().filename().string();
    std::string message;
    if (kind == "scene") {
      Result<Scene> r = parseScene(bytes, "fuzz.json");
      if (!r) message = r.error().message;
    } else {
      Result<GltfModel> r = importGltfMemory(reinterpret_cast<const std::uint8_t *>(bytes.data()),
                                             bytes.size(), "fuzz.gltf");
      if (!r) message = r.error().message;
    }
    EXPECT_EQ(message.find('\n'), std::string::npos) << e.path() << ": " << message;
    ++count;
  }
  EXPECT_GT(count, 0);
}

} // namespace
} // namespace sl
