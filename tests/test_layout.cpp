// The GPU structs of shaders/include/shadelab/gpu_types.h, as C++ lays them out, against
// glslang's reflection of the same blocks (tests/layout_probe.comp, compiled here with
// glslangValidator -q). static_asserts in engine/abi/shared_types.h pin the sizes; this test
// proves those numbers are what the shader compiler uses.
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "abi/shared_types.h"

namespace sl {
namespace {

std::map<std::string, long> reflectOffsets(std::string *blockSizes) {
  const std::string cmd = std::string(SHADELAB_GLSLANG) +
                          " -V --target-env vulkan1.3 -l -q "
                          "--reflect-all-block-variables -I" SHADELAB_SOURCE_DIR
                          "/shaders/include " +
                          SHADELAB_SOURCE_DIR "/tests/layout_probe.comp -o /dev/null 2>&1";
  std::unique_ptr<FILE, int (*)(FILE *)> pipe(popen(cmd.c_str(), "r"), pclose);
  std::map<std::string, long> offsets;
  if (!pipe) return offsets;
  char line[512];
  const std::regex member(R"(^([\w\.\[\]]+): offset (-?\d+), .*)");
  while (std::fgets(line, sizeof line, pipe.get())) {
    line[std::strcspn(line, "\r\n")] = 0;
    std::cmatch m;
    if (std::regex_match(line, m, member)) offsets[m[1]] = std::stol(m[2]);
    if (std::strstr(line, "Block: offset -1")) *blockSizes += std::string(line) + "\n";
  }
  return offsets;
}

TEST(Layout, CxxStructsMatchGlslangReflection) {
  std::string blocks;
  const std::map<std::string, long> r = reflectOffsets(&blocks);
  ASSERT_FALSE(r.empty()) << "glslangValidator printed no reflection";
  auto offset = [&](const std::string &name) {
    auto it = r.find(name);
    EXPECT_NE(it, r.end()) << name << " missing from the reflection";
    return it == r.end() ? -1L : it->second;
  };
  using namespace gpu;
  EXPECT_EQ(offset("frame.viewProj"), long(offsetof(GpuFrame, viewProj)));
  EXPECT_EQ(offset("frame.eye"), long(offsetof(GpuFrame, eye)));
  EXPECT_EQ(offset("frame.ambientSum"), long(offsetof(GpuFrame, ambientSum)));
  EXPECT_EQ(offset("frame.lightCounts"), long(offsetof(GpuFrame, lightCounts)));
  const long lights = long(offsetof(GpuFrame, lights));
  EXPECT_EQ(offset("frame.lights[0].position"), lights + long(offsetof(GpuLight, position)));
  EXPECT_EQ(offset("frame.lights[0].direction"), lights + long(offsetof(GpuLight, direction)));
  EXPECT_EQ(offset("frame.lights[0].ambient"), lights + long(offsetof(GpuLight, ambient)));
  EXPECT_EQ(offset("frame.lights[0].diffuse"), lights + long(offsetof(GpuLight, diffuse)));
  EXPECT_EQ(offset("frame.lights[0].specular"), lights + long(offsetof(GpuLight, specular)));
  EXPECT_EQ(offset("frame.lights[0].shadow"), lights + long(offsetof(GpuLight, shadow)));
  EXPECT_EQ(offset("frame.lights[1].position"), lights + long(sizeof(GpuLight)));
  const std::string last = "frame.lights[" + std::to_string(kMaxLights - 1) + "].shadow";
  EXPECT_EQ(offset(last),
            lights + long((kMaxLights - 1) * sizeof(GpuLight) + offsetof(GpuLight, shadow)));

  EXPECT_EQ(offset("objects[0].model"), long(offsetof(GpuObject, model)));
  EXPECT_EQ(offset("objects[0].normalMatrix"), long(offsetof(GpuObject, normalMatrix)));
  EXPECT_EQ(offset("objects[0].offsets"), long(offsetof(GpuObject, offsets)));
  EXPECT_EQ(offset("objects[0].uvRow0"), long(offsetof(GpuObject, uvRow0)));
  EXPECT_EQ(offset("objects[0].uvRow1"), long(offsetof(GpuObject, uvRow1)));
  EXPECT_EQ(offset("objects[0].proxyFromObject"), long(offsetof(GpuObject, proxyFromObject)));
  EXPECT_EQ(offset("faces[0].center"), long(offsetof(GpuFace, center)));
  EXPECT_EQ(offset("faces[0].normal"), long(offsetof(GpuFace, normal)));
  EXPECT_EQ(offset("push.object"), long(offsetof(GpuDrawConstants, object)));
  EXPECT_EQ(offset("push.material.ambient"),
            long(offsetof(GpuDrawConstants, material) + offsetof(GpuMaterial, ambient)));
  EXPECT_EQ(offset("push.material.diffuse"),
            long(offsetof(GpuDrawConstants, material) + offsetof(GpuMaterial, diffuse)));
  EXPECT_EQ(offset("push.material.specular"),
            long(offsetof(GpuDrawConstants, material) + offsetof(GpuMaterial, specular)));
  EXPECT_EQ(offset("push.material.emissive"),
            long(offsetof(GpuDrawConstants, material) + offsetof(GpuMaterial, emissive)));

  // Block sizes: "FrameBlock: offset -1, type ffffffff, size 12400, ..."
  auto blockSize = [&](const std::string &block) {
    const std::regex re(block + R"(: offset -1, type \w+, size (\d+))");
    std::smatch m;
    return std::regex_search(blocks, m, re) ? std::stol(m[1]) : -1L;
  };
  EXPECT_EQ(blockSize("FrameBlock"), long(sizeof(GpuFrame)));
  EXPECT_EQ(blockSize("ObjectBlock"), long(sizeof(GpuObject)));
  EXPECT_EQ(blockSize("FaceBlock"), long(sizeof(GpuFace)));
  EXPECT_EQ(blockSize("PushBlock"), long(sizeof(GpuDrawConstants)));
}

} // namespace
} // namespace sl
