// The glTF importer's errors (docs/gltf.md): wrong types, indices and byte ranges, the GLB
// container, limits and missing files. Every error must be one line that names the file.
#include "io/gltf_import.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "gltf_test_support.h"

namespace sl {
namespace {

using namespace gltf_test;
namespace fs = std::filesystem;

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
} // namespace
} // namespace sl
