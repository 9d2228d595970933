// The glTF importer's geometry (docs/gltf.md): small glTF files built in memory, with base64
// data-URI buffers, for each rule — winding of strips and fans, index types, sparse accessors,
// normalized texcoords, strides, flat normals, node matrices and the hierarchy.
#include "io/gltf_import.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include <glm/gtc/matrix_transform.hpp>

#include "gltf_test_support.h"

namespace sl {
namespace {

using namespace gltf_test;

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
} // namespace
} // namespace sl
