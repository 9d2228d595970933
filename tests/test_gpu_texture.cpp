// Textures on the GPU against the CPU sampler (texture/texture_sampler.h), with validation on.
// tests/texture_probe.comp (compiled at build time, tests/gpu.cmake) samples an uploaded texture
// with textureLod at a list of (u, v, lod) and writes the results to a buffer; each case compares
// them with sampleTexture. Tolerances come from the device's own precision limits:
// - nearest: bit-exact, at coordinates at least 1e-3 texel away from a texel edge (on an edge,
//   floor(u·W) may go either way);
// - linear: each weight may be off by 2^-(subTexelPrecisionBits + 1), so |Δ| ≤ D·2^-bits + 1e-6,
//   where D is the largest difference among the four texels used (D/256 on lavapipe), plus one
//   code for UNORM8 (see devicePrecision);
// - trilinear: that on both levels, plus the level blend off by 2^-(mipmapPrecisionBits + 1)
//   times the difference between the two levels' samples.
// Sampling cases compare with a CPU texture holding the texel values the GPU itself decodes
// (sampledCopy), so that they measure addressing and filtering alone; decoding (sRGB, UNORM) and
// mip generation have cases of their own. Each case prints its largest error and its largest
// error / tolerance.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>
#include <random>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "gpu/buffer.h"
#include "gpu/commands.h"
#include "gpu/descriptors.h"
#include "gpu/pipeline.h"
#include "gpu/shaders.h"
#include "render/scene_textures.h"
#include "gpu/vk_check.h"
#include "gpu_fixture.h"
#include "texture/procedural.h"
#include "texture/texture_image.h"
#include "texture/texture_sampler.h"

namespace sl {
namespace {

using Encoding = TextureImage::Encoding;

constexpr std::uint32_t kProbeGroupSize = 64; // local_size_x of texture_probe.comp

// One (u, v, lod) per query; .w is unused.
using Query = glm::vec4;

class GpuTexture : public test::GpuTest {
protected:
  void SetUp() override {
    GpuTest::SetUp();
    if (HasFatalFailure()) return;
    Result<std::vector<std::uint32_t>> code = loadSpirv(SHADELAB_TEXTURE_PROBE_SPV);
    ASSERT_TRUE(code.ok()) << code.error().message;
    module = createShaderModule(context, *code);
    setLayout = createDescriptorSetLayout(context, kBindings);
    pipelineLayout = createPipelineLayout(context, {setLayout}, 0);
    pipeline = createComputePipeline(context, module, pipelineLayout, {}, VK_NULL_HANDLE);
    pool = createDescriptorPool(context, kBindings, 1);
  }
  void TearDown() override {
    if (context.device) {
      vkDeviceWaitIdle(context.device);
      for (VkSampler s : samplers) vkDestroySampler(context.device, s, nullptr);
      for (Image &image : images) destroyImage(context, image);
      if (pool) vkDestroyDescriptorPool(context.device, pool, nullptr);
      if (pipeline) vkDestroyPipeline(context.device, pipeline, nullptr);
      if (pipelineLayout) vkDestroyPipelineLayout(context.device, pipelineLayout, nullptr);
      if (setLayout) vkDestroyDescriptorSetLayout(context.device, setLayout, nullptr);
      if (module) vkDestroyShaderModule(context.device, module, nullptr);
    }
    GpuTest::TearDown();
  }

  // Uploads `image` and keeps it until the test ends.
  const Image &upload(const TextureImage &image, bool mipmaps) {
    Result<Image> r = uploadTexture(context, image, mipmaps);
    EXPECT_TRUE(r.ok()) << r.error().message;
    images.push_back(r.ok() ? *r : Image{});
    return images.back();
  }

  VkSampler sampler(const TextureRef &ref, std::uint32_t mipLevels) {
    samplers.push_back(createTextureSampler(context, ref, mipLevels));
    return samplers.back();
  }

  // textureLod(image with sampler, q.xy, q.z) for every query.
  std::vector<glm::vec4> probe(const Image &image, VkSampler s, const std::vector<Query> &queries) {
    const VkDeviceSize size = queries.size() * sizeof(glm::vec4);
    Buffer in =
        createBuffer(context, size, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::HostVisible);
    Buffer out =
        createBuffer(context, size, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::HostVisible);
    std::memcpy(in.mapped, queries.data(), size);
    // The previous probe has finished (one-shot submissions wait), so the pool can be reused.
    VK_CHECK(vkResetDescriptorPool(context.device, pool, 0));
    VkDescriptorSet set = allocateDescriptorSet(context, pool, setLayout);
    const VkDescriptorImageInfo imageInfo{.sampler = s,
                                          .imageView = image.view,
                                          .imageLayout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    const VkWriteDescriptorSet write{.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET,
                                     .dstSet = set,
                                     .dstBinding = 0,
                                     .descriptorCount = 1,
                                     .descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                                     .pImageInfo = &imageInfo};
    vkUpdateDescriptorSets(context.device, 1, &write, 0, nullptr);
    writeBufferDescriptor(context, set, 1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, in);
    writeBufferDescriptor(context, set, 2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, out);
    VkCommandBuffer cmd = beginOneShot(context);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipelineLayout, 0, 1, &set, 0,
                            nullptr);
    vkCmdDispatch(cmd, std::uint32_t((queries.size() + kProbeGroupSize - 1) / kProbeGroupSize), 1,
                  1);
    memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
    endOneShot(context, cmd);
    std::vector<glm::vec4> results(queries.size());
    std::memcpy(results.data(), out.mapped, size);
    destroyBuffer(context, out);
    destroyBuffer(context, in);
    return results;
  }

  // Every level as the GPU holds it, in the image's encoding (tightly packed texels).
  std::vector<TextureImage> readLevels(const Image &image, Encoding encoding) {
    const VkDeviceSize texelBytes = encoding == Encoding::Float32 ? 16 : 4;
    std::vector<VkBufferImageCopy> regions;
    std::vector<TextureImage> levels;
    VkDeviceSize total = 0;
    for (std::uint32_t k = 0; k < image.mipLevels; ++k) {
      const std::uint32_t w = std::max(image.extent.width >> k, 1u);
      const std::uint32_t h = std::max(image.extent.height >> k, 1u);
      regions.push_back({.bufferOffset = total,
                         .imageSubresource = {.aspectMask = VK_IMAGE_ASPECT_COLOR_BIT,
                                              .mipLevel = k,
                                              .layerCount = 1},
                         .imageExtent = {w, h, 1}});
      levels.push_back(
          {.name = fmt::format("level {}", k), .width = w, .height = h, .encoding = encoding});
      total += texelBytes * w * h;
    }
    Buffer buffer =
        createBuffer(context, total, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUse::HostVisible);
    VkCommandBuffer cmd = beginOneShot(context);
    transitionImage(cmd, image, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                    VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                    VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
                    VK_ACCESS_2_TRANSFER_READ_BIT);
    vkCmdCopyImageToBuffer(cmd, image.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, buffer.buffer,
                           std::uint32_t(regions.size()), regions.data());
    transitionImage(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                    VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT,
                    VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                    VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
    memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
    endOneShot(context, cmd);
    for (std::uint32_t k = 0; k < levels.size(); ++k) {
      const auto *src = static_cast<const std::uint8_t *>(buffer.mapped) + regions[k].bufferOffset;
      const std::size_t bytes = texelBytes * levels[k].width * levels[k].height;
      if (encoding == Encoding::Float32) {
        levels[k].floats.resize(bytes / sizeof(float));
        std::memcpy(levels[k].floats.data(), src, bytes);
      } else {
        levels[k].bytes.assign(src, src + bytes);
      }
    }
    destroyBuffer(context, buffer);
    return levels;
  }

  // A CPU texture holding exactly the levels the GPU holds.
  CpuTexture cpuCopy(const Image &image, Encoding encoding) {
    CpuTexture t{.encoding = encoding};
    for (const TextureImage &level : readLevels(image, encoding)) {
      Result<CpuTexture> one = makeCpuTexture(level, false);
      EXPECT_TRUE(one.ok()) << one.error().message;
      if (one.ok()) t.levels.push_back(std::move(one->levels[0]));
    }
    return t;
  }

  // The same levels as the GPU's format conversion decodes them: each level read at its texel
  // centres at lod = level, where every bilinear weight is exactly 0 (trilinear sampler, clamp).
  // An 8-bit decode on the GPU may differ from the CPU's (see kSrgbDecodeSteps), so the sampling
  // cases compare filtering and addressing from identical texel values.
  CpuTexture sampledCopy(const Image &image, const CpuTexture &shape) {
    const TextureRef ref{.wrap = {WrapMode::Clamp, WrapMode::Clamp},
                         .filter = TextureFilter::Trilinear};
    VkSampler s = sampler(ref, image.mipLevels);
    CpuTexture t = shape;
    for (std::uint32_t k = 0; k < t.levels.size(); ++k) {
      CpuTextureLevel &level = t.levels[k];
      std::vector<Query> centres;
      for (std::uint32_t y = 0; y < level.height; ++y)
        for (std::uint32_t x = 0; x < level.width; ++x)
          centres.push_back({(x + 0.5f) / level.width, (y + 0.5f) / level.height, float(k), 0.0f});
      level.texels = probe(image, s, centres);
    }
    return t;
  }

  void sampleEveryWrapAndFilter(const Image &image, const CpuTexture &cpu, const char *label);

  static inline const std::vector<DescriptorBinding> kBindings = {
      {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_COMPUTE_BIT},
      {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
      {2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT}};
  VkShaderModule module = VK_NULL_HANDLE;
  VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
  VkPipelineLayout pipelineLayout = VK_NULL_HANDLE;
  VkPipeline pipeline = VK_NULL_HANDLE;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  std::deque<Image> images; // push_back keeps references to earlier images valid
  std::vector<VkSampler> samplers;
};

// Deterministic texels: bytes (or floats in [0, 1]) from a fixed seed.
TextureImage randomImage(std::uint32_t w, std::uint32_t h, Encoding encoding, unsigned seed) {
  std::mt19937 rng(seed);
  TextureImage image{
      .name = fmt::format("random {}x{}", w, h), .width = w, .height = h, .encoding = encoding};
  if (encoding == Encoding::Float32) {
    std::uniform_real_distribution<float> d(0.0f, 1.0f);
    for (std::size_t i = 0; i < std::size_t(w) * h * 4; ++i) image.floats.push_back(d(rng));
  } else {
    std::uniform_int_distribution<int> d(0, 255);
    for (std::size_t i = 0; i < std::size_t(w) * h * 4; ++i)
      image.bytes.push_back(std::uint8_t(d(rng)));
  }
  return image;
}

// Queries over the ranges that break naive wrap maths: negative uv ([-3.75, 0.25], the hard
// case), uv > 1, |uv| near 1000, texel centres and corners of the image; lod from below 0 to past
// the last level.
std::vector<Query> makeQueries(std::uint32_t size, float maxLod) {
  std::mt19937 rng(7);
  std::vector<Query> q;
  auto lod = [&] { return std::uniform_real_distribution<float>(-1.0f, maxLod + 1.0f)(rng); };
  auto add = [&](float u0, float u1, float v0, float v1, int count) {
    std::uniform_real_distribution<float> du(u0, u1), dv(v0, v1);
    for (int i = 0; i < count; ++i) q.push_back({du(rng), dv(rng), lod(), 0.0f});
  };
  add(-3.75f, 0.25f, -3.75f, 0.25f, 800);
  add(0.75f, 7.3f, -1.5f, 7.3f, 300);
  add(-1000.6f, -999.6f, 999.6f, 1000.6f, 200);
  add(-0.05f, 0.05f, 0.95f, 1.05f, 100);
  for (std::uint32_t y = 0; y < size; ++y)
    for (std::uint32_t x = 0; x < size; ++x)
      q.push_back({(x + 0.5f) / size, (y + 0.5f) / size, lod(), 0.0f});
  for (glm::vec2 uv : {glm::vec2(-1000.6f, 7.3f), glm::vec2(7.3f, -1000.6f),
                       glm::vec2(-3.75f, 0.25f), glm::vec2(0.0f), glm::vec2(1.0f), glm::vec2(0.5f)})
    for (float l : {-1.0f, 0.0f, 0.5f, 1.0f, 2.25f, maxLod, maxLod + 3.0f})
      q.push_back({uv.x, uv.y, l, 0.0f});
  return q;
}

// Whether x is at least 1e-3 texel away from an integer (nearest is exact there).
bool awayFromEdge(double x) {
  const double f = x - std::floor(x);
  return f > 1e-3 && f < 1.0 - 1e-3;
}

// The largest difference, over channels, among the texels a bilinear sample of `level` at uv
// uses (border colour included): read through the CPU sampler's own nearest path.
float footprintRange(const CpuTextureLevel &level, const SamplerDesc &s, glm::vec2 uv) {
  const CpuTexture one{.levels = {level}};
  const SamplerDesc nearest{.wrap = s.wrap, .filter = TextureFilter::Nearest, .border = s.border};
  const double x = double(uv.x) * level.width - 0.5, y = double(uv.y) * level.height - 0.5;
  glm::vec4 lo(INFINITY), hi(-INFINITY);
  for (int dj = 0; dj < 2; ++dj)
    for (int di = 0; di < 2; ++di) {
      const glm::vec2 centre{float((std::floor(x) + di + 0.5) / level.width),
                             float((std::floor(y) + dj + 0.5) / level.height)};
      const glm::vec4 t = sampleTexture(one, nearest, centre, 0.0f);
      lo = glm::min(lo, t);
      hi = glm::max(hi, t);
    }
  const glm::vec4 d = hi - lo;
  return std::max({d.r, d.g, d.b, d.a});
}

float maxAbs(glm::vec4 v) {
  v = glm::abs(v);
  return std::max({v.r, v.g, v.b, v.a});
}

struct Precision {
  double weight;   // largest error of one filter weight
  double blend;    // largest error of the level blend factor
  double rounding; // arithmetic at the format's precision
};

// From the device's limits. UNORM8 adds one code: lavapipe filters UNORM8 with repeat or
// clamp-to-edge on both axes in 8-bit fixed point and returns 8-bit results (measured up to 0.75
// code beyond the weight terms). sRGB texels are decoded to float before filtering, so their
// results are not quantised.
Precision devicePrecision(const GpuContext &c, Encoding encoding) {
  return {std::ldexp(1.0, -int(c.properties.limits.subTexelPrecisionBits) - 1),
          std::ldexp(1.0, -int(c.properties.limits.mipmapPrecisionBits) - 1),
          encoding == Encoding::Unorm8 ? 1.0 / 255 : 0.0};
}

// The tolerance for one query (see the file comment). Nearest: 0.
double tolerance(const CpuTexture &t, const SamplerDesc &s, Query q, Precision p) {
  if (s.filter == TextureFilter::Nearest) return 0.0;
  const glm::vec2 uv{q.x, q.y};
  const double bilinear = 2 * p.weight;
  if (s.filter == TextureFilter::Linear)
    return bilinear * footprintRange(t.levels[0], s, uv) + p.rounding + 1e-6;
  const double last = double(t.levels.size() - 1);
  const double lambda = std::clamp(double(q.z), 0.0, last);
  const std::size_t d0 = std::size_t(lambda), d1 = std::min(d0 + 1, t.levels.size() - 1);
  const CpuTexture l0{.levels = {t.levels[d0]}}, l1{.levels = {t.levels[d1]}};
  const SamplerDesc linear{.wrap = s.wrap, .filter = TextureFilter::Linear, .border = s.border};
  const float levelGap =
      maxAbs(sampleTexture(l1, linear, uv, 0) - sampleTexture(l0, linear, uv, 0));
  return bilinear *
             std::max(footprintRange(t.levels[d0], s, uv), footprintRange(t.levels[d1], s, uv)) +
         p.blend * levelGap + p.rounding + 1e-6;
}

struct CaseResult {
  std::size_t compared = 0, failed = 0;
  double maxError = 0, maxRatio = 0; // error, and error / tolerance (linear and trilinear)
  std::string firstFailure;
};

CaseResult compare(const CpuTexture &t, const SamplerDesc &s, const std::vector<Query> &queries,
                   const std::vector<glm::vec4> &gpu, Precision p) {
  CaseResult r;
  const double w = t.levels[0].width, h = t.levels[0].height;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const Query q = queries[i];
    if (s.filter == TextureFilter::Nearest && !(awayFromEdge(q.x * w) && awayFromEdge(q.y * h)))
      continue;
    const glm::vec4 cpu = sampleTexture(t, s, {q.x, q.y}, q.z);
    const double error = maxAbs(gpu[i] - cpu);
    const double tol = tolerance(t, s, q, p);
    ++r.compared;
    r.maxError = std::max(r.maxError, error);
    if (tol > 0) r.maxRatio = std::max(r.maxRatio, error / tol);
    const bool ok = s.filter == TextureFilter::Nearest ? gpu[i] == cpu : error <= tol;
    if (!ok && r.failed++ == 0)
      r.firstFailure = fmt::format("uv ({}, {}) lod {}: gpu ({}, {}, {}, {}) cpu ({}, {}, {}, {}), "
                                   "tolerance {}",
                                   q.x, q.y, q.z, gpu[i].r, gpu[i].g, gpu[i].b, gpu[i].a, cpu.r,
                                   cpu.g, cpu.b, cpu.a, tol);
  }
  return r;
}

// Every wrap mode × filter on a 16×16 texture with its full GPU-generated chain (five levels).
void GpuTexture::sampleEveryWrapAndFilter(const Image &image, const CpuTexture &cpu,
                                          const char *label) {
  constexpr WrapMode kWraps[] = {WrapMode::Repeat, WrapMode::Mirror, WrapMode::Clamp,
                                 WrapMode::Border};
  constexpr TextureFilter kFilters[] = {TextureFilter::Nearest, TextureFilter::Linear,
                                        TextureFilter::Linear, TextureFilter::Trilinear};
  const std::vector<Query> queries = makeQueries(image.extent.width, float(image.mipLevels - 1));
  const Precision p = devicePrecision(context, cpu.encoding);
  for (WrapMode wrap : kWraps)
    for (std::size_t f = 0; f < std::size(kFilters); ++f) {
      const TextureFilter filter = kFilters[f];
      // The second linear case wraps v differently from u, to catch swapped axes.
      const WrapMode wrapV = f == 2 ? kWraps[(int(wrap) + 1) % 4] : wrap;
      const TextureRef ref{
          .wrap = {wrap, wrapV}, .filter = filter, .border = BorderColor::OpaqueWhite};
      const std::vector<glm::vec4> gpu = probe(image, sampler(ref, image.mipLevels), queries);
      const SamplerDesc s = samplerDesc(ref);
      const CaseResult r = compare(cpu, s, queries, gpu, p);
      const std::string name =
          fmt::format("{} {}/{} {}", label, toString(wrap), toString(wrapV), toString(filter));
      std::printf("%-32s %4zu compared, max |d| %.3g, max |d|/tolerance %.3g\n", name.c_str(),
                  r.compared, r.maxError, r.maxRatio);
      EXPECT_GT(r.compared, queries.size() / 2) << name;
      EXPECT_EQ(r.failed, 0u) << name << ": " << r.failed << " above tolerance; first "
                              << r.firstFailure;
    }
}

// The GPU's sRGB decode against the exact curve, in units of the code's step to its nearer
// neighbour: within half a step, every decoded value is still nearer its own code's exact value
// than any other code's. Lavapipe decodes with a polynomial (measured: 0.35 step, 1.2e-3 linear
// at most); an exact decode (a table) would meet ~1e-7.
constexpr double kSrgbDecodeSteps = 0.5;

// Largest |decoded − exact(code)| / (step to the nearer neighbouring code) over channels r, g, b.
double srgbDecodeSteps(glm::vec4 decoded, const std::uint8_t *codes) {
  double worst = 0;
  for (int c = 0; c < 3; ++c) {
    const int b = codes[c];
    const double exact = srgbToLinear(b / 255.0);
    const double below = b > 0 ? exact - srgbToLinear((b - 1) / 255.0) : 1.0;
    const double above = b < 255 ? srgbToLinear((b + 1) / 255.0) - exact : 1.0;
    worst = std::max(worst, std::abs(decoded[c] - exact) / std::min(below, above));
  }
  return worst;
}

// Checks a sampled copy against the exact decode of the same levels: sRGB within
// kSrgbDecodeSteps, UNORM and float within float rounding.
void expectDecodedClose(const CpuTexture &sampled, const CpuTexture &exact,
                        const std::vector<TextureImage> &bytes) {
  double steps = 0, error = 0;
  for (std::size_t k = 0; k < exact.levels.size(); ++k)
    for (std::size_t i = 0; i < exact.levels[k].texels.size(); ++i) {
      const glm::vec4 s = sampled.levels[k].texels[i], e = exact.levels[k].texels[i];
      if (exact.encoding == Encoding::Srgb8) {
        steps = std::max(steps, srgbDecodeSteps(s, &bytes[k].bytes[4 * i]));
        error = std::max(error, double(std::abs(s.a - e.a)));
      } else {
        error = std::max(error, double(maxAbs(s - e)));
      }
    }
  std::printf("decoded texels: max %.3g code steps (sRGB colour), max |d| %.3g otherwise\n", steps,
              error);
  EXPECT_LE(steps, kSrgbDecodeSteps);
  EXPECT_LE(error, 1.2e-7); // one ulp of values up to 1
}

TEST_F(GpuTexture, Srgb8SamplingMatchesTheCpuSampler) {
  const TextureImage texels = randomImage(16, 16, Encoding::Srgb8, 1);
  const Image &image = upload(texels, true);
  ASSERT_EQ(image.mipLevels, 5u);
  const CpuTexture exact = cpuCopy(image, Encoding::Srgb8);
  const CpuTexture sampled = sampledCopy(image, exact);
  expectDecodedClose(sampled, exact, readLevels(image, Encoding::Srgb8));
  sampleEveryWrapAndFilter(image, sampled, "srgb8");
}

TEST_F(GpuTexture, Unorm8SamplingMatchesTheCpuSampler) {
  const TextureImage texels = randomImage(16, 16, Encoding::Unorm8, 2);
  const Image &image = upload(texels, true);
  ASSERT_EQ(image.mipLevels, 5u);
  const CpuTexture exact = cpuCopy(image, Encoding::Unorm8);
  const CpuTexture sampled = sampledCopy(image, exact);
  expectDecodedClose(sampled, exact, {});
  sampleEveryWrapAndFilter(image, sampled, "unorm8");
}

TEST_F(GpuTexture, Float32SamplingMatchesTheCpuSampler) {
  // Float texels need no decode: the CPU copy of the read-back levels is the reference as is.
  const TextureImage texels = randomImage(16, 16, Encoding::Float32, 3);
  const Image &image = upload(texels, true);
  ASSERT_EQ(image.mipLevels, 5u);
  sampleEveryWrapAndFilter(image, cpuCopy(image, Encoding::Float32), "float32");
}

TEST_F(GpuTexture, Srgb8AndUnorm8DecodeTheSameBytes) {
  // Every code in every channel (alpha too), as R8G8B8A8_SRGB and as R8G8B8A8_UNORM, read at
  // texel centres with nearest. sRGB decodes colour with the sRGB curve and alpha as b/255;
  // UNORM is b/255, exact to float rounding.
  TextureImage srgb{.name = "codes", .width = 16, .height = 16, .encoding = Encoding::Srgb8};
  for (int b = 0; b < 256; ++b)
    srgb.bytes.insert(srgb.bytes.end(), {std::uint8_t(b), std::uint8_t(255 - b),
                                         std::uint8_t((b * 7) % 256), std::uint8_t(b)});
  TextureImage unorm = srgb;
  unorm.encoding = Encoding::Unorm8;
  std::vector<Query> centres;
  for (int b = 0; b < 256; ++b)
    centres.push_back({(b % 16 + 0.5f) / 16, (b / 16 + 0.5f) / 16, 0, 0});
  const TextureRef ref{.wrap = {WrapMode::Clamp, WrapMode::Clamp},
                       .filter = TextureFilter::Nearest};
  const Image &srgbImage = upload(srgb, false);
  const Image &unormImage = upload(unorm, false);
  ASSERT_EQ(srgbImage.format, VK_FORMAT_R8G8B8A8_SRGB);
  ASSERT_EQ(unormImage.format, VK_FORMAT_R8G8B8A8_UNORM);
  const std::vector<glm::vec4> s = probe(srgbImage, sampler(ref, 1), centres);
  const std::vector<glm::vec4> u = probe(unormImage, sampler(ref, 1), centres);
  double srgbSteps = 0, srgbError = 0, alphaError = 0, unormError = 0;
  for (int b = 0; b < 256; ++b) {
    const std::uint8_t *texel = &srgb.bytes[std::size_t(b) * 4];
    srgbSteps = std::max(srgbSteps, srgbDecodeSteps(s[b], texel));
    for (int c = 0; c < 3; ++c)
      srgbError = std::max(srgbError, std::abs(s[b][c] - srgbToLinear(texel[c] / 255.0)));
    alphaError = std::max(alphaError, double(std::abs(s[b].a - float(texel[3] / 255.0))));
    for (int c = 0; c < 4; ++c)
      unormError = std::max(unormError, double(std::abs(u[b][c] - float(texel[c] / 255.0))));
    EXPECT_EQ(s[b].r == 0.0f, b == 0) << "code " << b; // 0 and 1 are exact
    EXPECT_EQ(s[b].r == 1.0f, b == 255) << "code " << b;
  }
  std::printf("sRGB decode: max %.3g code steps (%.3g linear); sRGB alpha max |d| %.3g; UNORM "
              "max |d| %.3g\n",
              srgbSteps, srgbError, alphaError, unormError);
  EXPECT_LE(srgbSteps, kSrgbDecodeSteps);
  EXPECT_LE(alphaError, 1.2e-7);
  EXPECT_LE(unormError, 1.2e-7); // one ulp of values up to 1
}

TEST_F(GpuTexture, Srgb8FiltersInLinear) {
  // Texel 0 black, texel 1 white; half-way between their centres the filtered value is linear
  // 0.5. Filtering the encoded values would give srgbToLinear(0.5) ≈ 0.214 instead.
  TextureImage image{.name = "black-white",
                     .width = 2,
                     .height = 1,
                     .encoding = Encoding::Srgb8,
                     .bytes = {0, 0, 0, 255, 255, 255, 255, 255}};
  const TextureRef ref{.wrap = {WrapMode::Clamp, WrapMode::Clamp}, .filter = TextureFilter::Linear};
  const std::vector<glm::vec4> g =
      probe(upload(image, false), sampler(ref, 1), {{0.5f, 0.5f, 0, 0}});
  std::printf("half-way sample: %.7f\n", g[0].r);
  EXPECT_NEAR(g[0].r, 0.5f, 1.0f / 256);
  EXPECT_NEAR(g[0].b, 0.5f, 1.0f / 256);
  EXPECT_EQ(g[0].a, 1.0f);
}

// Largest difference between two levels in codes (8-bit) and in value (float).
struct LevelDiff {
  int codes = 0;
  float value = 0;
};
LevelDiff levelDiff(const TextureImage &a, const TextureImage &b) {
  LevelDiff d;
  for (std::size_t i = 0; i < a.bytes.size(); ++i)
    d.codes = std::max(d.codes, std::abs(int(a.bytes[i]) - int(b.bytes[i])));
  for (std::size_t i = 0; i < a.floats.size(); ++i)
    d.value = std::max(d.value, std::abs(a.floats[i] - b.floats[i]));
  return d;
}

// Float levels: the blit's texel-centre coordinates carry float rounding, which moves a weight
// off 0.5 by ~1e-6 (measured 1.6e-6 on values in [0, 1]).
constexpr float kBlitFloatTolerance = 1e-5f;

// GPU-generated levels against the CPU, in the stored encoding, two ways:
// - one step: GPU level k against the CPU's blit of the GPU's level k − 1: at most one code (the
//   GPU's rounding, and for sRGB its approximate decode and encode), kBlitFloatTolerance;
// - the whole chain against makeCpuTexture: each level can add one code to the difference it
//   inherits, so at most k codes at level k (`chainCodes` caps it lower where a case allows).
void expectGeneratedLevelsMatch(const std::vector<TextureImage> &gpu, const CpuTexture &cpu,
                                int chainCodes) {
  ASSERT_EQ(gpu.size(), cpu.levels.size());
  for (std::size_t k = 0; k < gpu.size(); ++k) {
    const TextureImage chain = encodeTextureLevel(cpu.levels[k], cpu.encoding);
    ASSERT_EQ(gpu[k].width, chain.width) << "level " << k;
    ASSERT_EQ(gpu[k].height, chain.height) << "level " << k;
    const LevelDiff whole = levelDiff(gpu[k], chain);
    LevelDiff step;
    if (k > 0) {
      Result<CpuTexture> fromAbove = makeCpuTexture(gpu[k - 1], true);
      ASSERT_TRUE(fromAbove.ok());
      step = levelDiff(gpu[k], encodeTextureLevel(fromAbove->levels[1], cpu.encoding));
    }
    std::printf("level %zu (%ux%u): one step %d codes %.3g; whole chain %d codes %.3g\n", k,
                chain.width, chain.height, step.codes, step.value, whole.codes, whole.value);
    EXPECT_LE(step.codes, 1) << "level " << k;
    EXPECT_LE(step.value, kBlitFloatTolerance) << "level " << k;
    EXPECT_LE(whole.codes, std::min(int(k), chainCodes)) << "level " << k;
    EXPECT_LE(whole.value, kBlitFloatTolerance) << "level " << k;
  }
}

TEST_F(GpuTexture, GeneratedMipsOfACheckerMatchTheCpuChain) {
  // 64², 8 squares: levels 1-3 keep pure squares, levels 4-6 average the two colours.
  Result<TextureImage> checker = makeChecker(8, {0.8f, 0.1f, 0.05f}, {0.05f, 0.3f, 0.9f}, 64);
  ASSERT_TRUE(checker.ok());
  const Image &image = upload(*checker, true);
  ASSERT_EQ(image.mipLevels, 7u);
  Result<CpuTexture> cpu = makeCpuTexture(*checker, true);
  ASSERT_TRUE(cpu.ok());
  expectGeneratedLevelsMatch(readLevels(image, Encoding::Srgb8), *cpu, 1);
}

TEST_F(GpuTexture, GeneratedMipsOfOddSizesMatchTheCpuChain) {
  // 48×20 → 24×10 → 12×5 → 6×2 → 3×1 → 1×1: the 5 → 2 and 3 → 1 steps are not halvings.
  for (Encoding encoding : {Encoding::Srgb8, Encoding::Unorm8, Encoding::Float32}) {
    const char *const kNames[] = {"srgb8", "unorm8", "float32"};
    SCOPED_TRACE(kNames[int(encoding)]);
    const TextureImage texels = randomImage(48, 20, encoding, 4);
    const Image &image = upload(texels, true);
    ASSERT_EQ(image.mipLevels, 6u);
    Result<CpuTexture> cpu = makeCpuTexture(texels, true);
    ASSERT_TRUE(cpu.ok());
    expectGeneratedLevelsMatch(readLevels(image, encoding), *cpu, 255);
  }
}

TEST_F(GpuTexture, CpuBuiltLevelsUploadAsGiven) {
  // uploadTexture's fallback where a format cannot be blitted: the CPU chain, uploaded as is.
  Result<TextureImage> grid = makeUvGrid(4, 32);
  ASSERT_TRUE(grid.ok());
  Result<CpuTexture> cpu = makeCpuTexture(*grid, true);
  ASSERT_TRUE(cpu.ok());
  std::vector<TextureImage> levels;
  for (const CpuTextureLevel &level : cpu->levels)
    levels.push_back(encodeTextureLevel(level, Encoding::Srgb8));
  Result<Image> image = uploadTextureLevels(context, levels);
  ASSERT_TRUE(image.ok()) << image.error().message;
  images.push_back(*image);
  ASSERT_EQ(image->mipLevels, 6u);
  const std::vector<TextureImage> back = readLevels(*image, Encoding::Srgb8);
  for (std::size_t k = 0; k < levels.size(); ++k)
    EXPECT_EQ(back[k].bytes, levels[k].bytes) << "level " << k;
  levels.erase(levels.begin() + 1);
  EXPECT_FALSE(uploadTextureLevels(context, levels).ok()); // level 1 now has level 2's size
}

TEST_F(GpuTexture, MalformedImagesAreErrors) {
  TextureImage image{.name = "short.png", .width = 4, .height = 4, .encoding = Encoding::Srgb8};
  image.bytes.resize(12);
  Result<Image> r = uploadTexture(context, image, true);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("short.png"), std::string::npos) << r.error().message;
}

TEST_F(GpuTexture, AnisotropicSamplersAreValidationClean) {
  // Created at min(8, limit) and with a request far above the limit (clamped, not refused), then
  // used once. Values are only checked to be in the texture's range: with textureLod in a compute
  // shader lavapipe's anisotropic path measures a footprint from neighbouring invocations'
  // coordinates, so its results differ from the isotropic reference (measured up to 0.93); the
  // renderer samples with implicit derivatives in fragment shaders, where that is the design.
  ASSERT_TRUE(context.hasAnisotropy);
  const float anisotropy = std::min(8.0f, maxAnisotropy(context));
  EXPECT_EQ(anisotropy, 8.0f); // lavapipe's limit is 16
  const TextureImage texels = randomImage(16, 16, Encoding::Srgb8, 5);
  const Image &image = upload(texels, true);
  const std::vector<Query> queries = makeQueries(16, 4.0f);
  for (float requested : {anisotropy, 1000.0f}) {
    const TextureRef ref{.filter = TextureFilter::Trilinear, .anisotropy = requested};
    const std::vector<glm::vec4> gpu = probe(image, sampler(ref, image.mipLevels), queries);
    for (const glm::vec4 &g : gpu)
      ASSERT_TRUE(glm::all(glm::greaterThanEqual(g, glm::vec4(0.0f))) &&
                  glm::all(glm::lessThanEqual(g, glm::vec4(1.0f))));
  }
}

} // namespace
} // namespace sl
