#include "accuracy/effects.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string_view>
#include <tuple>

#include <unistd.h>

#include <fmt/format.h>

#include "accuracy/sweeps.h"
#include "core/log.h"
#include "core/stats.h"
#include "reference/exact_reference.h"
#include "render/render_frame.h"

namespace sl {

namespace fs = std::filesystem;

namespace {

// One configuration of a timed comparison: a scene on the GPU, its target and frame options.
struct TimedConfig {
  Scene scene;
  FrameOptions options;
  GpuScene gpuScene{};
  OffscreenTarget target{};
  std::vector<double> gpuMs;
};

// Configurations are timed interleaved, so each holds its own scene and target on the session's
// renderer while the comparison runs; release frees them.
void prepare(GpuSession &gpu, TimedConfig &c) {
  c.gpuScene = uploadScene(gpu.renderer, c.scene);
  c.target = createOffscreenTarget(gpu.context, {c.scene.output.width, c.scene.output.height},
                                   ColorFormat::Float32, c.scene.output.samples);
}

void release(GpuSession &gpu, TimedConfig &c) {
  destroyOffscreenTarget(gpu.context, c.target);
  destroyGpuScene(gpu.renderer, c.gpuScene);
}

// Uploads every configuration, renders `warmup` frames of each (the first creates its pipelines),
// then `frames` rounds of one frame of each in turn: the machine's drift hits all of them alike.
void timeInterleaved(GpuSession &gpu, std::vector<TimedConfig> &configs, int warmup, int frames) {
  for (TimedConfig &c : configs) {
    prepare(gpu, c);
    c.options.readback = false;
    for (int i = 0; i < std::max(warmup, 1); ++i)
      renderFrame(gpu.renderer, c.gpuScene, c.scene, c.target, c.options);
  }
  for (int f = 0; f < frames; ++f)
    for (TimedConfig &c : configs)
      c.gpuMs.push_back(renderFrame(gpu.renderer, c.gpuScene, c.scene, c.target, c.options).gpuMs);
}

ImageF renderImage(GpuSession &gpu, TimedConfig &c) {
  FrameOptions options = c.options;
  options.readback = true;
  renderFrame(gpu.renderer, c.gpuScene, c.scene, c.target, options);
  return readbackImage(c.target);
}

struct EffectScene {
  std::string effect, what;
  Scene scene;
};

// The effects scene as authored, then with each effect turned on: shadows from its first
// directional and first point light (added if it has none), the sky with its first Phong sphere
// (else its first object) a mirror, and MSAA at 4 samples (or the most the device supports).
std::vector<EffectScene> effectScenes(Scene base, const std::vector<std::uint32_t> &sampleCounts,
                                      bool quick) {
  if (quick) {
    base.output.width = 240;
    base.output.height = 100;
  }
  base.output.samples = 1;
  std::vector<EffectScene> out{{"baseline", "the scene as authored", base}};

  Scene shadows = base;
  bool directional = false, point = false;
  for (Light &l : shadows.lights) {
    if (l.type == LightType::Directional && !directional)
      l.shadows.enabled = directional = true;
    else if (l.type == LightType::Point && !point)
      l.shadows.enabled = point = true;
  }
  if (!directional) {
    Light l;
    l.type = LightType::Directional;
    l.direction = glm::normalize(glm::vec3(-0.5f, -1.0f, -0.7f));
    l.diffuse = l.specular = glm::vec3(0.4f);
    l.shadows.enabled = true;
    shadows.lights.push_back(l);
  }
  if (!point) {
    Light l;
    l.type = LightType::Point;
    l.position = shadows.camera.target + glm::vec3(2.0f, 3.0f, 2.0f);
    l.diffuse = l.specular = glm::vec3(0.4f);
    l.shadows.enabled = true;
    shadows.lights.push_back(l);
  }
  const std::uint32_t mapSize = quick ? 256u : LightShadows{}.resolution;
  for (Light &l : shadows.lights) l.shadows.resolution = mapSize;
  out.push_back(
      {"shadows",
       fmt::format("directional light's map + point light's cube (7 maps of {}²)", mapSize),
       shadows});

  Scene environment = base;
  environment.environment.enabled = true;
  environment.environment.type = EnvironmentType::Sky;
  if (!environment.objects.empty()) {
    std::size_t mirror = 0;
    for (std::size_t i = 0; i < environment.objects.size(); ++i) {
      const Object &o = environment.objects[i];
      if (o.mesh.type == MeshType::Sphere &&
          o.shading.value_or(environment.output.shading) == ShadingMethod::Phong) {
        mirror = i;
        break;
      }
    }
    Material m = environment.materials.at(environment.objects[mirror].material);
    m.name = "bench mirror";
    m.reflect = 0.8f;
    environment.materials.push_back(m);
    environment.objects[mirror].material = std::uint32_t(environment.materials.size() - 1);
  }
  out.push_back({"environment", "procedural sky; one sphere a mirror (reflect 0.8)", environment});

  const bool has4 = std::find(sampleCounts.begin(), sampleCounts.end(), 4u) != sampleCounts.end();
  const std::uint32_t samples =
      has4 ? 4u
           : (sampleCounts.empty() ? 1u
                                   : *std::max_element(sampleCounts.begin(), sampleCounts.end()));
  if (samples > 1) {
    Scene msaa = base;
    msaa.output.samples = samples;
    out.push_back({fmt::format("msaa{}", samples),
                   fmt::format("{} samples per pixel, resolved at the end", samples), msaa});
  }
  return out;
}

std::vector<EffectCostRow> measureEffectCosts(GpuSession &gpu,
                                              const std::vector<EffectScene> &scenes, int warmup,
                                              int frames) {
  std::vector<TimedConfig> configs;
  for (const EffectScene &e : scenes) configs.push_back({.scene = e.scene});
  timeInterleaved(gpu, configs, warmup, frames);
  std::vector<EffectCostRow> rows;
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    const TimedConfig &c = configs[i];
    std::vector<double> gpuMs = c.gpuMs;
    EffectCostRow row{.effect = scenes[i].effect,
                      .what = scenes[i].what,
                      .width = c.scene.output.width,
                      .height = c.scene.output.height,
                      .samples = c.scene.output.samples,
                      .gpuMedianMs = median(c.gpuMs),
                      .gpuP10Ms = nearestRankPercentile(gpuMs, 10),
                      .gpuP90Ms = nearestRankPercentile(gpuMs, 90),
                      .ratio = 0};
    row.ratio = row.gpuMedianMs / median(configs[0].gpuMs);
    rows.push_back(row);
  }
  for (TimedConfig &c : configs) release(gpu, c);
  return rows;
}

// The baseline scene (no shadows, no environment) as authored and all Phong, each drawn by the
// on-demand variants and with every effect compiled in.
std::vector<UnusedEffectRow> measureUnusedEffects(GpuSession &gpu, const Scene &baseline,
                                                  int warmup, int frames) {
  const std::pair<std::string, std::optional<ShadingMethod>> variants[] = {
      {"as authored", std::nullopt}, {"all Phong", ShadingMethod::Phong}};
  std::vector<TimedConfig> configs;
  for (const auto &[name, shading] : variants) {
    configs.push_back({.scene = baseline, .options = {.shading = shading}});
    configs.push_back(
        {.scene = baseline, .options = {.shading = shading, .compileAllEffects = true}});
  }
  timeInterleaved(gpu, configs, warmup, frames);
  std::vector<UnusedEffectRow> rows;
  for (std::size_t i = 0; i < std::size(variants); ++i) {
    UnusedEffectRow row{.scene = variants[i].first,
                        .onDemandMs = median(configs[2 * i].gpuMs),
                        .compiledInMs = median(configs[2 * i + 1].gpuMs),
                        .ratio = 0};
    row.ratio = row.onDemandMs / row.compiledInMs;
    rows.push_back(row);
  }
  for (TimedConfig &c : configs) release(gpu, c);
  return rows;
}

// Sets an environment variable for its lifetime, then restores the previous value.
class ScopedEnv {
public:
  ScopedEnv(const char *name, const std::string &value) : name_(name) {
    if (const char *old = std::getenv(name)) old_ = old;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_)
      ::setenv(name_, old_->c_str(), 1);
    else
      ::unsetenv(name_);
  }
  ScopedEnv(const ScopedEnv &) = delete;
  ScopedEnv &operator=(const ScopedEnv &) = delete;

private:
  const char *name_;
  std::optional<std::string> old_;
};

// The session's renderer's first frame of `scene`: what it created and how long it took. Ends the
// renderer, which saves its pipeline cache, and measures the file.
PipelineCreationRow firstFrameCreations(GpuSession &gpu, const Scene &scene,
                                        const FrameOptions &options) {
  PipelineCreationRow row;
  useScene(gpu, scene);
  useTarget(gpu, {scene.output.width, scene.output.height}, ColorFormat::Float32,
            scene.output.samples);
  row.firstFrameMs = renderFrame(gpu.renderer, gpu.scene, scene, gpu.target, options).cpuMs;
  for (const PipelineCreation &pc : gpu.renderer.creations) {
    ++row.pipelines;
    row.cacheHits += pc.cacheHit ? 1u : 0u;
    row.totalMs += pc.milliseconds;
    row.maxMs = std::max(row.maxMs, pc.milliseconds);
  }
  const fs::path file = gpu.renderer.pipelineCache.file;
  endRenderer(gpu); // saves the pipeline cache
  std::error_code ec;
  if (!file.empty() && fs::exists(file, ec)) row.cacheFileBytes = fs::file_size(file, ec);
  return row;
}

// One scene in a session of its own with an empty Mesa shader cache (MESA_SHADER_CACHE_DIR, set
// before the context) and an empty pipeline cache file (SHADELAB_PIPELINE_CACHE), both in `dir`:
// a first renderer (cold), a second one that loads the cache the first saved (warm), and a third
// with no pipeline cache, Mesa's own cache warm (what the warm row owes to Mesa rather than to the
// VkPipelineCache).
Result<void> measureCreations(const BenchOptions &o, const fs::path &dir, const std::string &name,
                              const Scene &scene, const FrameOptions &options,
                              std::vector<PipelineCreationRow> &rows) {
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir / "mesa", ec);
  if (ec) return Error{fmt::format("{}: cannot create: {}", dir.string(), ec.message())};
  const ScopedEnv mesa("MESA_SHADER_CACHE_DIR", (dir / "mesa").string());
  GpuSession gpu;
  for (const char *cache : {"cold", "warm", "warm-mesa-only"}) {
    const bool off = std::string_view(cache) == "warm-mesa-only";
    const ScopedEnv pipelines("SHADELAB_PIPELINE_CACHE",
                              off ? std::string("off") : (dir / "pipelines.bin").string());
    const bool cold = std::string_view(cache) == "cold";
    const Result<void> started = cold ? startSession(gpu, o.device) : startRenderer(gpu);
    if (!started) return started.error();
    PipelineCreationRow row = firstFrameCreations(gpu, scene, options);
    row.scene = name;
    row.cache = cache;
    log::info("bench: pipelines {} {}: {} in {:.1f} ms, first frame {:.1f} ms, {} cache hits, "
              "cache file {} bytes",
              name, cache, row.pipelines, row.totalMs, row.firstFrameMs, row.cacheHits,
              row.cacheFileBytes);
    rows.push_back(row);
  }
  if (validationMessages(gpu) > 0)
    return Error{
        fmt::format("{} Vulkan validation messages during the benchmark", validationMessages(gpu))};
  return {};
}

// Per scene, measureCreations in a temporary folder of its own.
Result<std::vector<PipelineCreationRow>>
measurePipelineCreation(const BenchOptions &o, const std::vector<EffectScene> &scenes) {
  std::vector<std::tuple<std::string, Scene, FrameOptions>> list;
  // --quick: the baseline and the shadows scene only (each cold context compiles for ~0.7 s).
  for (const EffectScene &e : scenes)
    if (!o.quick || list.size() < 2) list.push_back({e.effect, e.scene, FrameOptions{}});
  if (!o.quick)
    list.push_back({"compile-all", scenes.front().scene, FrameOptions{.compileAllEffects = true}});
  const fs::path tmp = fs::temp_directory_path() / fmt::format("shadelab-bench-{}", ::getpid());
  std::vector<PipelineCreationRow> rows;
  for (const auto &[name, scene, options] : list)
    if (Result<void> ok = measureCreations(o, tmp / name, name, scene, options, rows); !ok)
      return ok.error();
  std::error_code ec;
  fs::remove_all(tmp, ec);
  return rows;
}

// data/scenes/box_on_plane.json (also tests/test_gpu_shadows.cpp's scene) at size², its sun's
// shadow map at `resolution` (0: no shadows).
Scene boxOnPlane(Scene s, std::uint32_t size, std::uint32_t resolution) {
  s.output.width = s.output.height = size;
  Light &sun = s.lights.at(1);
  sun.shadows.enabled = resolution > 0;
  sun.shadows.resolution = std::max(resolution, 16u);
  return s;
}

std::vector<ShadowResolutionRow> measureShadowResolutions(GpuSession &gpu, const Scene &box,
                                                          bool quick, int warmup, int frames) {
  const std::uint32_t size = quick ? 96 : 320;
  const std::vector<std::uint32_t> resolutions =
      quick ? std::vector<std::uint32_t>{0, 256, 1024}
            : std::vector<std::uint32_t>{0, 256, 512, 1024, 2048};
  const ExactReferenceResult ref = renderExactReference(boxOnPlane(box, size, 1024));
  std::vector<TimedConfig> configs;
  for (std::uint32_t res : resolutions) configs.push_back({.scene = boxOnPlane(box, size, res)});
  timeInterleaved(gpu, configs, warmup, frames);
  const double withoutMs = median(configs[0].gpuMs);
  std::vector<ShadowResolutionRow> rows;
  for (std::size_t i = 0; i < configs.size(); ++i) {
    const ImageF image = renderImage(gpu, configs[i]);
    Result<ImageMetrics> m = compareImages(image, ref.image, CompareMask::BothCovered);
    ShadowResolutionRow row{.resolution = resolutions[i], .width = size, .height = size};
    row.rmse = m ? m->rmse : std::nan("");
    row.maxAbs = m ? m->maxAbs : std::nan("");
    row.p99 = m ? m->p99 : std::nan("");
    row.gpuMedianMs = median(configs[i].gpuMs);
    row.shadowPassMs = row.gpuMedianMs - withoutMs;
    row.ratio = row.gpuMedianMs / withoutMs;
    rows.push_back(row);
  }
  for (TimedConfig &c : configs) release(gpu, c);
  return rows;
}

// A finely tessellated sphere against the background, one directional light: at the silhouette
// a pixel is partly covered, which one sample per pixel cannot show.
Scene msaaSphere(std::uint32_t size) {
  Scene s;
  s.output.width = s.output.height = size;
  s.output.background = {0.02f, 0.03f, 0.04f};
  s.output.shading = ShadingMethod::Phong;
  s.camera.position = {0.0f, 1.2f, 3.5f};
  Material m;
  m.ambient = {0.1f, 0.05f, 0.05f};
  m.diffuse = {0.7f, 0.4f, 0.3f};
  m.specular = glm::vec3(0.5f);
  m.shininess = 24.0f;
  s.materials = {m};
  Object o;
  o.mesh.segments = 128;
  o.mesh.rings = 64;
  s.objects = {o};
  Light ambient;
  ambient.type = LightType::Ambient;
  ambient.ambient = glm::vec3(0.2f);
  Light sun;
  sun.type = LightType::Directional;
  sun.direction = glm::normalize(glm::vec3(-1.0f, -1.0f, -1.0f));
  sun.diffuse = {0.9f, 0.8f, 0.7f};
  sun.specular = glm::vec3(0.8f);
  s.lights = {ambient, sun};
  return s;
}

std::vector<MsaaErrorRow> measureMsaaError(GpuSession &gpu, bool quick, int warmup, int frames) {
  const Scene base = msaaSphere(quick ? 64 : 256);
  const ImageF ref = renderExactReference(base, {.samplesPerAxis = 4}).image;
  std::vector<TimedConfig> configs;
  for (std::uint32_t n : supportedSampleCounts(gpu.context)) {
    if (n > 8) continue;
    Scene s = base;
    s.output.samples = n;
    configs.push_back({.scene = s});
  }
  timeInterleaved(gpu, configs, warmup, frames);
  std::vector<MsaaErrorRow> rows;
  for (TimedConfig &c : configs) {
    const ImageF image = renderImage(gpu, c);
    MsaaErrorRow row{.samples = c.scene.output.samples,
                     .width = image.width,
                     .height = image.height,
                     .coverageError = 0,
                     .rmse = 0,
                     .gpuMedianMs = median(c.gpuMs)};
    for (std::size_t i = 0; i < image.pixels.size(); ++i)
      row.coverageError += std::abs(double(image.pixels[i].a) - double(ref.pixels[i].a));
    Result<ImageMetrics> m = compareImages(image, ref, CompareMask::All);
    row.rmse = m ? m->rmse : std::nan("");
    rows.push_back(row);
  }
  for (TimedConfig &c : configs) release(gpu, c);
  return rows;
}

} // namespace

Result<EffectsReport> runEffects(GpuSession &gpu, const BenchOptions &o, int warmup, int frames) {
  const fs::path path = "data/scenes/default.json";
  Result<BenchScene> base = loadBenchScene(path);
  if (!base) return base.error();
  EffectsReport e;
  e.scene = base->name;
  const std::vector<EffectScene> scenes =
      effectScenes(base->scene, supportedSampleCounts(gpu.context), o.quick);
  log::info("bench: effects: costs");
  e.costs = measureEffectCosts(gpu, scenes, warmup, frames);
  log::info("bench: effects: unused effects");
  e.unused = measureUnusedEffects(gpu, scenes.front().scene, warmup, frames);
  log::info("bench: effects: pipeline creation");
  Result<std::vector<PipelineCreationRow>> pipelines = measurePipelineCreation(o, scenes);
  if (!pipelines) return pipelines.error();
  e.pipelines = std::move(*pipelines);
  log::info("bench: effects: shadow-map resolution");
  Result<BenchScene> box = loadBenchScene("data/scenes/box_on_plane.json");
  if (!box) return box.error();
  e.shadowResolutions = measureShadowResolutions(gpu, box->scene, o.quick, warmup, frames);
  log::info("bench: effects: MSAA edge error");
  e.msaa = measureMsaaError(gpu, o.quick, warmup, frames);
  return e;
}

} // namespace sl
