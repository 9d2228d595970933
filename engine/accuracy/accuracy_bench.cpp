#include "accuracy/accuracy_bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <ostream>
#include <string_view>
#include <tuple>

#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/log.h"
#include "gpu/shaders.h"
#include "image/image_io.h"
#include "reference/exact_reference.h"
#include "render/render_frame.h"
#include "io/scene_loader.h"

namespace sl {

namespace fs = std::filesystem;

namespace {

struct Tessellation {
  std::uint32_t segments, rings, icoLevel;
};

struct Sweeps {
  std::vector<Tessellation> tessellations;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> resolutions;
  std::vector<std::uint32_t> lightCounts;
  Tessellation baseTessellation;
  std::pair<std::uint32_t, std::uint32_t> baseResolution;
  std::uint32_t baseLights;
};

Sweeps sweepsFor(bool quick) {
  if (quick)
    return {
        {{8, 4, 0}, {32, 16, 2}, {128, 64, 4}}, {{320, 240}}, {1, 8}, {32, 16, 2}, {320, 240}, 8};
  Sweeps s;
  for (std::uint32_t i = 0, seg = 8; i < 8; ++i, seg *= 2)
    s.tessellations.push_back({seg, seg / 2, i});
  s.resolutions = {{320, 240}, {640, 480}, {1280, 720}, {1920, 1080}};
  s.lightCounts = {1, 8, 32};
  s.baseTessellation = {64, 32, 3};
  s.baseResolution = {1280, 720};
  s.baseLights = 8;
  return s;
}

// The scene with its spheres tessellated as `t`, its output size `w`×`h` and `lights` point lights
// on a ring above the camera target (the scene's ambient lights kept).
Scene configure(const Scene &base, Tessellation t, std::uint32_t w, std::uint32_t h,
                std::uint32_t lights) {
  Scene s = base;
  s.output.width = w;
  s.output.height = h;
  for (Object &o : s.objects) {
    if (o.mesh.type == MeshType::Sphere) {
      o.mesh.segments = t.segments;
      o.mesh.rings = t.rings;
    } else if (o.mesh.type == MeshType::Icosphere) {
      o.mesh.subdivisions = t.icoLevel;
    }
  }
  std::vector<Light> kept;
  for (const Light &l : s.lights)
    if (l.type == LightType::Ambient) kept.push_back(l);
  const glm::vec3 centre = s.camera.target;
  const float radius = 0.8f * glm::length(s.camera.position - centre);
  for (std::uint32_t i = 0; i < lights; ++i) {
    const float a = 6.2831853f * (float(i) + 0.25f) / float(lights);
    Light l;
    l.type = LightType::Point;
    l.position = centre + glm::vec3(radius * std::cos(a), 0.6f * radius, radius * std::sin(a));
    l.diffuse = glm::vec3(1.6f / float(lights));
    l.specular = glm::vec3(1.2f / float(lights));
    l.attenuation = {1.0f, 0.02f, 0.005f};
    kept.push_back(l);
  }
  s.lights = kept;
  return s;
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, std::size_t(std::lround(p * double(v.size() - 1))));
  return v[i];
}

fs::path resolveScene(const fs::path &p) {
  if (fs::exists(p) || p.is_absolute()) return p;
  const fs::path fromSource = fs::path(SHADELAB_SOURCE_DIR) / p;
  return fs::exists(fromSource) ? fromSource : p;
}

std::string csvEscape(const std::string &s) {
  return s.find(',') == std::string::npos ? s : "\"" + s + "\"";
}

struct Gpu {
  GpuContext context;
  Renderer renderer;
  ~Gpu() {
    destroyRenderer(renderer);
    destroyContext(context);
  }
};

nlohmann::json toJson(const BenchRow &r) {
  return {{"scene", r.scene},
          {"sweep", r.sweep},
          {"method", toString(r.method)},
          {"width", r.width},
          {"height", r.height},
          {"segments", r.segments},
          {"rings", r.rings},
          {"triangles", r.triangles},
          {"lights", r.lights},
          {"gpu_ms_median", r.gpuMedianMs},
          {"gpu_ms_p10", r.gpuP10Ms},
          {"gpu_ms_p90", r.gpuP90Ms},
          {"cpu_ms_median", r.cpuMedianMs},
          {"first_frame_ms", r.firstFrameMs},
          {"vertex_invocations", r.statistics.vertexInvocations},
          {"fragment_invocations", r.statistics.fragmentInvocations},
          {"compute_invocations", r.statistics.computeInvocations},
          {"primitives", r.statistics.clippingPrimitives},
          {"shading_rmse", r.shading.rmse},
          {"shading_psnr",
           std::isfinite(r.shading.psnr) ? nlohmann::json(r.shading.psnr) : nlohmann::json("inf")},
          {"shading_max", r.shading.maxAbs},
          {"shading_p99", r.shading.p99},
          {"shading_pixels", r.shading.compared},
          {"silhouette_pixels", r.silhouette},
          {"reference_seconds", r.referenceSeconds}};
}

// ---- The effects section ---------------------------------------------------------------------

// One configuration of a timed comparison: a scene on the GPU, its target and frame options.
struct TimedConfig {
  Scene scene;
  FrameOptions options;
  GpuScene gpuScene{};
  OffscreenTarget target{};
  std::vector<double> gpuMs;
};

void prepare(Gpu &gpu, TimedConfig &c) {
  c.gpuScene = uploadScene(gpu.renderer, c.scene);
  c.target = createOffscreenTarget(gpu.context, {c.scene.output.width, c.scene.output.height},
                                   ColorFormat::Float32, c.scene.output.samples);
}

void release(Gpu &gpu, TimedConfig &c) {
  destroyOffscreenTarget(gpu.context, c.target);
  destroyGpuScene(gpu.renderer, c.gpuScene);
}

// Uploads every configuration, renders `warmup` frames of each (the first creates its pipelines),
// then `frames` rounds of one frame of each in turn: the machine's drift hits all of them alike.
void timeInterleaved(Gpu &gpu, std::vector<TimedConfig> &configs, int warmup, int frames) {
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

ImageF renderImage(Gpu &gpu, TimedConfig &c) {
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

std::vector<EffectCostRow> measureEffectCosts(Gpu &gpu, const std::vector<EffectScene> &scenes,
                                              int warmup, int frames) {
  std::vector<TimedConfig> configs;
  for (const EffectScene &e : scenes) configs.push_back({.scene = e.scene});
  timeInterleaved(gpu, configs, warmup, frames);
  std::vector<EffectCostRow> rows;
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    const TimedConfig &c = configs[i];
    EffectCostRow row{.effect = scenes[i].effect,
                      .what = scenes[i].what,
                      .width = c.scene.output.width,
                      .height = c.scene.output.height,
                      .samples = c.scene.output.samples,
                      .gpuMedianMs = percentile(c.gpuMs, 0.5),
                      .gpuP10Ms = percentile(c.gpuMs, 0.1),
                      .gpuP90Ms = percentile(c.gpuMs, 0.9),
                      .ratio = 0};
    row.ratio = row.gpuMedianMs / percentile(configs[0].gpuMs, 0.5);
    rows.push_back(row);
  }
  for (TimedConfig &c : configs) release(gpu, c);
  return rows;
}

// The baseline scene (no shadows, no environment) as authored and all Phong, each drawn by the
// on-demand variants and with every effect compiled in.
std::vector<UnusedEffectRow> measureUnusedEffects(Gpu &gpu, const Scene &baseline, int warmup,
                                                  int frames) {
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
                        .onDemandMs = percentile(configs[2 * i].gpuMs, 0.5),
                        .compiledInMs = percentile(configs[2 * i + 1].gpuMs, 0.5),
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

// One renderer's first frame of `scene`: what it created and how long it took.
Result<PipelineCreationRow> firstFrameCreations(Gpu &gpu, const Scene &scene,
                                                const FrameOptions &options) {
  Result<Renderer> r = createRenderer(gpu.context);
  if (!r) return r.error();
  PipelineCreationRow row;
  gpu.renderer = std::move(*r);
  TimedConfig c{.scene = scene, .options = options};
  prepare(gpu, c);
  row.firstFrameMs = renderFrame(gpu.renderer, c.gpuScene, c.scene, c.target, c.options).cpuMs;
  for (const PipelineCreation &pc : gpu.renderer.creations) {
    ++row.pipelines;
    row.cacheHits += pc.cacheHit ? 1u : 0u;
    row.totalMs += pc.milliseconds;
    row.maxMs = std::max(row.maxMs, pc.milliseconds);
  }
  const fs::path file = gpu.renderer.pipelineCache.file;
  release(gpu, c);
  destroyRenderer(gpu.renderer); // saves the pipeline cache
  std::error_code ec;
  if (!file.empty() && fs::exists(file, ec)) row.cacheFileBytes = fs::file_size(file, ec);
  return row;
}

// Per scene, in a context of its own with an empty Mesa shader cache (MESA_SHADER_CACHE_DIR) and
// an empty pipeline cache file (SHADELAB_PIPELINE_CACHE), both in a temporary folder: a first
// renderer (cold), a second one that loads the cache the first saved (warm), and a third with no
// pipeline cache, Mesa's own cache warm (what the warm row owes to Mesa rather than to the
// VkPipelineCache).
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
  for (const auto &[name, scene, options] : list) {
    const fs::path dir = tmp / name;
    std::error_code ec;
    fs::remove_all(dir, ec);
    fs::create_directories(dir / "mesa", ec);
    if (ec) return Error{fmt::format("{}: cannot create: {}", dir.string(), ec.message())};
    const ScopedEnv mesa("MESA_SHADER_CACHE_DIR", (dir / "mesa").string());
    Gpu gpu;
    Result<GpuContext> c = createContext({.validation = o.validation, .device = o.device});
    if (!c) return c.error();
    gpu.context = std::move(*c);
    for (const char *cache : {"cold", "warm", "warm-mesa-only"}) {
      const bool off = std::string_view(cache) == "warm-mesa-only";
      const ScopedEnv pipelines("SHADELAB_PIPELINE_CACHE",
                                off ? std::string("off") : (dir / "pipelines.bin").string());
      Result<PipelineCreationRow> created = firstFrameCreations(gpu, scene, options);
      if (!created) return created.error();
      PipelineCreationRow row = *created;
      row.scene = name;
      row.cache = cache;
      log::info("bench: pipelines {} {}: {} in {:.1f} ms, first frame {:.1f} ms, {} cache hits, "
                "cache file {} bytes",
                name, cache, row.pipelines, row.totalMs, row.firstFrameMs, row.cacheHits,
                row.cacheFileBytes);
      rows.push_back(row);
    }
    if (gpu.context.validation->total() > 0)
      return Error{fmt::format("{} Vulkan validation messages during the benchmark",
                               gpu.context.validation->total())};
  }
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

std::vector<ShadowResolutionRow> measureShadowResolutions(Gpu &gpu, const Scene &box, bool quick,
                                                          int warmup, int frames) {
  const std::uint32_t size = quick ? 96 : 320;
  const std::vector<std::uint32_t> resolutions =
      quick ? std::vector<std::uint32_t>{0, 256, 1024}
            : std::vector<std::uint32_t>{0, 256, 512, 1024, 2048};
  const ExactReferenceResult ref = renderExactReference(boxOnPlane(box, size, 1024));
  std::vector<TimedConfig> configs;
  for (std::uint32_t res : resolutions) configs.push_back({.scene = boxOnPlane(box, size, res)});
  timeInterleaved(gpu, configs, warmup, frames);
  const double withoutMs = percentile(configs[0].gpuMs, 0.5);
  std::vector<ShadowResolutionRow> rows;
  for (std::size_t i = 0; i < configs.size(); ++i) {
    const ImageF image = renderImage(gpu, configs[i]);
    Result<ImageMetrics> m = compareImages(image, ref.image, CompareMask::BothCovered);
    ShadowResolutionRow row{.resolution = resolutions[i], .width = size, .height = size};
    row.rmse = m ? m->rmse : std::nan("");
    row.maxAbs = m ? m->maxAbs : std::nan("");
    row.p99 = m ? m->p99 : std::nan("");
    row.gpuMedianMs = percentile(configs[i].gpuMs, 0.5);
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

std::vector<MsaaErrorRow> measureMsaaError(Gpu &gpu, bool quick, int warmup, int frames) {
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
                     .gpuMedianMs = percentile(c.gpuMs, 0.5)};
    for (std::size_t i = 0; i < image.pixels.size(); ++i)
      row.coverageError += std::abs(double(image.pixels[i].a) - double(ref.pixels[i].a));
    Result<ImageMetrics> m = compareImages(image, ref, CompareMask::All);
    row.rmse = m ? m->rmse : std::nan("");
    rows.push_back(row);
  }
  for (TimedConfig &c : configs) release(gpu, c);
  return rows;
}

Result<EffectsReport> runEffects(Gpu &gpu, const BenchOptions &o, int warmup, int frames) {
  const fs::path path = "data/scenes/default.json";
  Result<Scene> base = loadSceneFile(resolveScene(path));
  if (!base) return base.error();
  EffectsReport e;
  e.scene = path.stem().string();
  const std::vector<EffectScene> scenes =
      effectScenes(*base, supportedSampleCounts(gpu.context), o.quick);
  log::info("bench: effects: costs");
  e.costs = measureEffectCosts(gpu, scenes, warmup, frames);
  log::info("bench: effects: unused effects");
  e.unused = measureUnusedEffects(gpu, scenes.front().scene, warmup, frames);
  log::info("bench: effects: pipeline creation");
  Result<std::vector<PipelineCreationRow>> pipelines = measurePipelineCreation(o, scenes);
  if (!pipelines) return pipelines.error();
  e.pipelines = std::move(*pipelines);
  log::info("bench: effects: shadow-map resolution");
  Result<Scene> box = loadSceneFile(resolveScene("data/scenes/box_on_plane.json"));
  if (!box) return box.error();
  e.shadowResolutions = measureShadowResolutions(gpu, *box, o.quick, warmup, frames);
  log::info("bench: effects: MSAA edge error");
  e.msaa = measureMsaaError(gpu, o.quick, warmup, frames);
  return e;
}

nlohmann::json toJson(const EffectCostRow &r) {
  return {{"effect", r.effect},       {"what", r.what},           {"width", r.width},
          {"height", r.height},       {"samples", r.samples},     {"gpu_ms_median", r.gpuMedianMs},
          {"gpu_ms_p10", r.gpuP10Ms}, {"gpu_ms_p90", r.gpuP90Ms}, {"ratio_to_baseline", r.ratio}};
}

nlohmann::json toJson(const UnusedEffectRow &r) {
  return {{"scene", r.scene},
          {"on_demand_ms", r.onDemandMs},
          {"compiled_in_ms", r.compiledInMs},
          {"ratio", r.ratio}};
}

nlohmann::json toJson(const PipelineCreationRow &r) {
  return {{"scene", r.scene},
          {"cache", r.cache},
          {"pipelines", r.pipelines},
          {"cache_hits", r.cacheHits},
          {"total_ms", r.totalMs},
          {"max_ms", r.maxMs},
          {"first_frame_ms", r.firstFrameMs},
          {"cache_file_bytes", r.cacheFileBytes}};
}

nlohmann::json toJson(const ShadowResolutionRow &r) {
  return {{"resolution", r.resolution},
          {"width", r.width},
          {"height", r.height},
          {"rmse", r.rmse},
          {"max", r.maxAbs},
          {"p99", r.p99},
          {"gpu_ms_median", r.gpuMedianMs},
          {"shadow_pass_ms", r.shadowPassMs},
          {"ratio_to_no_shadows", r.ratio}};
}

nlohmann::json toJson(const MsaaErrorRow &r) {
  return {{"samples", r.samples}, {"width", r.width},
          {"height", r.height},   {"coverage_error_pixels", r.coverageError},
          {"rmse", r.rmse},       {"gpu_ms_median", r.gpuMedianMs}};
}

template <typename Row> nlohmann::json toJsonArray(const std::vector<Row> &rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const Row &r : rows) a.push_back(toJson(r));
  return a;
}

nlohmann::json toJson(const EffectsReport &e) {
  return {{"scene", e.scene},
          {"costs", toJsonArray(e.costs)},
          {"unused", toJsonArray(e.unused)},
          {"pipelines", toJsonArray(e.pipelines)},
          {"shadow_resolution", toJsonArray(e.shadowResolutions)},
          {"msaa", toJsonArray(e.msaa)}};
}

// One line per element of `rows` (JSON objects with the same keys), after a header of the device,
// driver and build as comments and a line of the keys.
Result<void> writeCsv(const BenchReport &report, const fs::path &file, const nlohmann::json &rows) {
  std::ofstream csv(file);
  csv << "# device: " << report.device << "\n# driver: " << report.driver
      << "\n# build: " << report.build << "\n";
  const nlohmann::json first = rows.empty() ? nlohmann::json::object() : rows.front();
  bool head = true;
  for (auto it = first.begin(); it != first.end(); ++it)
    csv << (head ? "" : ",") << it.key(), head = false;
  csv << "\n";
  for (const nlohmann::json &row : rows) {
    head = true;
    for (auto it = row.begin(); it != row.end(); ++it) {
      csv << (head ? "" : ",")
          << (it->is_string() ? csvEscape(it->get<std::string>()) : it->dump());
      head = false;
    }
    csv << "\n";
  }
  if (!csv) return Error{fmt::format("{}: cannot write", file.string())};
  return {};
}

Result<void> writeOutputs(const BenchReport &report, const fs::path &dir) {
  nlohmann::json j;
  j["device"] = report.device;
  j["driver"] = report.driver;
  j["build"] = report.build;
  j["seconds"] = report.seconds;
  j["rows"] = nlohmann::json::array();
  for (const BenchRow &r : report.rows) j["rows"].push_back(toJson(r));
  j["pipelines"] = nlohmann::json::array();
  for (auto &[name, ms] : report.pipelineCreations)
    j["pipelines"].push_back({{"name", name}, {"create_ms", ms}});
  j["effects"] = toJson(report.effects);
  {
    std::ofstream out(dir / "results.json");
    out << j.dump(2) << "\n";
    if (!out) return Error{fmt::format("{}: cannot write", (dir / "results.json").string())};
  }
  if (Result<void> w = writeCsv(report, dir / "results.csv", toJsonArray(report.rows)); !w)
    return w;
  const nlohmann::json &e = j["effects"];
  for (const char *section : {"costs", "unused", "pipelines", "shadow_resolution", "msaa"})
    if (!e[section].empty())
      if (Result<void> w =
              writeCsv(report, dir / fmt::format("effects_{}.csv", section), e[section]);
          !w)
        return w;
  return {};
}

void writeEffectsReport(std::ostream &md, const EffectsReport &e) {
  if (e.costs.empty()) return;
  md << "\n## Effects on demand (" << e.scene << ")\n\n"
     << "GPU time: median of the timed frames, interleaved round-robin across the rows of each "
        "table; ratios are within this run.\n\n"
     << "### What an effect costs when used\n\n"
     << "| effect | what | size | GPU ms [p10, p90] | × baseline |\n|---|---|---|---|---|\n";
  for (const EffectCostRow &r : e.costs)
    md << fmt::format("| {} | {} | {}×{} | {:.2f} [{:.2f}, {:.2f}] | {:.2f} |\n", r.effect, r.what,
                      r.width, r.height, r.gpuMedianMs, r.gpuP10Ms, r.gpuP90Ms, r.ratio);
  md << "\n### What unused effects cost: on demand (a) against everything compiled in (b)\n\n"
     << "| scene | (a) on demand ms | (b) compiled in ms | (a)/(b) |\n|---|---|---|---|\n";
  for (const UnusedEffectRow &r : e.unused)
    md << fmt::format("| {} | {:.2f} | {:.2f} | {:.3f} |\n", r.scene, r.onDemandMs, r.compiledInMs,
                      r.ratio);
  md << "\n### Pipeline creation for the first frame\n\n"
     << "Each scene in a context of its own, Mesa's shader cache and the pipeline cache empty "
        "(cold); then a second renderer loading the saved pipeline cache (warm); then a third "
        "with no pipeline cache (warm-mesa-only). Creation ms: vkCreate*Pipelines (creation "
        "feedback); first frame ms: wall time of the first frame, creation included. lavapipe's "
        "VkPipelineCache holds only its header (the file's size below) and llvmpipe compiles "
        "the LLVM code of a shader variant when it is first drawn, so what a warm first frame "
        "saves comes from Mesa's own on-disk shader cache, not from the pipeline cache.\n\n"
     << "| scene | cache | pipelines | creation ms | slowest ms | first frame ms | cache hits | "
        "cache file bytes |\n|---|---|---|---|---|---|---|---|\n";
  for (const PipelineCreationRow &r : e.pipelines)
    md << fmt::format("| {} | {} | {} | {:.1f} | {:.1f} | {:.1f} | {} | {} |\n", r.scene, r.cache,
                      r.pipelines, r.totalMs, r.maxMs, r.firstFrameMs, r.cacheHits,
                      r.cacheFileBytes);
  md << "\n### Shadow-map resolution against shadow rays (box on a plane)\n\n"
     << "Error of the GPU Phong image against the exact reference with shadow rays, where both "
        "cover; resolution 0 = shadows off.\n\n"
     << "| resolution | size | RMSE | p99 | max | GPU ms | shadows ms (with − without) | × no "
        "shadows "
        "|\n|---|---|---|---|---|---|---|---|\n";
  for (const ShadowResolutionRow &r : e.shadowResolutions)
    md << fmt::format("| {} | {}×{} | {:.5f} | {:.4f} | {:.4f} | {:.2f} | {:.2f} | {:.2f} |\n",
                      r.resolution ? fmt::format("{}²", r.resolution) : std::string("off"), r.width,
                      r.height, r.rmse, r.p99, r.maxAbs, r.gpuMedianMs, r.shadowPassMs, r.ratio);
  md << "\n### MSAA against a 4×4-supersampled exact reference (a sphere)\n\n"
     << "| samples | size | coverage error px | RMSE (all pixels) | GPU ms "
        "|\n|---|---|---|---|---|\n";
  for (const MsaaErrorRow &r : e.msaa)
    md << fmt::format("| {} | {}×{} | {:.1f} | {:.5f} | {:.2f} |\n", r.samples, r.width, r.height,
                      r.coverageError, r.rmse, r.gpuMedianMs);
}

void writeReport(const BenchReport &report, const fs::path &dir, bool plots) {
  std::ofstream md(dir / "report.md");
  md << "# shadelab bench\n\n"
     << "Device: " << report.device << " (" << report.driver << "); build " << report.build << "; "
     << fmt::format("{:.0f}", report.seconds) << " s.\n\n"
     << "GPU time: median of the timed frames (timestamp queries), [p10, p90] in brackets. Error "
        "against the exact reference (1 sample per pixel): shading RMSE and max where both cover "
        "the "
        "pixel; silhouette = pixels covered in only one of the two.\n";
  std::string lastTable;
  for (const BenchRow &r : report.rows) {
    const std::string table = r.scene + " / " + r.sweep;
    if (table != lastTable) {
      md << "\n## " << table << "\n\n"
         << "| method | size | spheres | triangles | lights | GPU ms | CPU ms | shading RMSE | "
            "shading max | "
            "silhouette px |\n|---|---|---|---|---|---|---|---|---|---|\n";
      lastTable = table;
    }
    md << fmt::format("| {} | {}×{} | {}×{} | {} | {} | {:.2f} [{:.2f}, {:.2f}] | {:.2f} | {:.5f} "
                      "| {:.4f} | {} |\n",
                      toString(r.method), r.width, r.height, r.segments, r.rings, r.triangles,
                      r.lights, r.gpuMedianMs, r.gpuP10Ms, r.gpuP90Ms, r.cpuMedianMs,
                      r.shading.rmse, r.shading.maxAbs, r.silhouette);
  }
  md << "\n## Pipeline creation\n\n| pipeline | ms |\n|---|---|\n";
  for (auto &[name, ms] : report.pipelineCreations)
    md << fmt::format("| {} | {:.2f} |\n", name, ms);
  writeEffectsReport(md, report.effects);
  if (plots)
    md << "\n## Plots\n\n![error vs time](error_vs_time.png)\n\n![time vs "
          "resolution](time_vs_resolution.png)\n\n"
          "![time vs lights](time_vs_lights.png)\n\n![images](images.png)\n";
}

bool runPlots(const fs::path &dir) {
  const fs::path script = executableDirectory() / "plot_bench.py";
  if (!fs::exists(script)) {
    log::warn("bench: {} not found; no plots", script.string());
    return false;
  }
  // Debian's interpreter first: python3-matplotlib installs there, while a python3 earlier on PATH
  // (pyenv, a virtualenv) may lack it.
  const char *python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string cmd = fmt::format("{} '{}' '{}'", python, script.string(), dir.string());
  if (std::system(cmd.c_str()) != 0) {
    log::warn(
        "bench: plotting failed (python3 with matplotlib is needed: package python3-matplotlib)");
    return false;
  }
  return true;
}

} // namespace

Result<BenchReport> runBench(const BenchOptions &o) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<fs::path> scenePaths = o.scenes;
  if (scenePaths.empty())
    scenePaths = {"data/scenes/bench_sphere.json", "data/scenes/default.json"};
  if (!o.sweeps) scenePaths.clear();
  std::vector<std::pair<std::string, Scene>> scenes;
  for (const fs::path &p : scenePaths) {
    Result<Scene> s = loadSceneFile(resolveScene(p));
    if (!s) return s.error();
    scenes.push_back({p.stem().string(), std::move(*s)});
  }
  std::error_code ec;
  fs::create_directories(o.outDir / "images", ec);
  if (ec) return Error{fmt::format("{}: cannot create: {}", o.outDir.string(), ec.message())};

  Gpu gpu;
  Result<GpuContext> c = createContext({.validation = o.validation, .device = o.device});
  if (!c) return c.error();
  gpu.context = std::move(*c);
  Result<Renderer> r = createRenderer(gpu.context);
  if (!r) return r.error();
  gpu.renderer = std::move(*r);

  BenchReport report;
  report.device = gpu.context.chosen.name;
  report.driver = gpu.context.chosen.driver;
  report.build = fmt::format("shadelab 0.1.0, {}", SHADELAB_BUILD_TYPE);
  const Sweeps sw = sweepsFor(o.quick);
  const int frames = o.quick ? std::min(o.frames, 5) : o.frames;
  const int warmup = o.quick ? 1 : o.warmup;

  struct Config {
    std::string sweep;
    Tessellation t;
    std::uint32_t w, h, lights;
  };
  // A progress line on a terminal only; logs get the per-configuration lines of --verbose.
  const bool progress = ::isatty(STDERR_FILENO);
  const std::size_t total =
      scenes.size() * 3 * (sw.tessellations.size() + sw.resolutions.size() + sw.lightCounts.size());
  for (auto &[name, base] : scenes) {
    std::vector<Config> configs;
    for (Tessellation t : sw.tessellations)
      configs.push_back(
          {"tessellation", t, sw.baseResolution.first, sw.baseResolution.second, sw.baseLights});
    for (auto [w, h] : sw.resolutions)
      configs.push_back({"resolution", sw.baseTessellation, w, h, sw.baseLights});
    for (std::uint32_t n : sw.lightCounts)
      configs.push_back(
          {"lights", sw.baseTessellation, sw.baseResolution.first, sw.baseResolution.second, n});
    std::map<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>, ExactReferenceResult>
        references;
    for (const Config &cfg : configs) {
      const Scene scene = configure(base, cfg.t, cfg.w, cfg.h, cfg.lights);
      auto key = std::tuple(cfg.w, cfg.h, cfg.lights);
      if (!references.count(key)) references[key] = renderExactReference(scene);
      const ExactReferenceResult &ref = references[key];
      GpuScene gpuScene = uploadScene(gpu.renderer, scene);
      OffscreenTarget target =
          createOffscreenTarget(gpu.context, {cfg.w, cfg.h}, ColorFormat::Float32);
      for (ShadingMethod m : kAllShadingMethods) {
        const FrameOptions first{.shading = m};
        BenchRow row{};
        row.scene = name;
        row.sweep = cfg.sweep;
        row.method = m;
        row.width = cfg.w;
        row.height = cfg.h;
        row.segments = cfg.t.segments;
        row.rings = cfg.t.rings;
        row.triangles = gpuScene.triangleCount;
        row.lights = cfg.lights;
        row.firstFrameMs = renderFrame(gpu.renderer, gpuScene, scene, target, first).cpuMs;
        const ImageF image = readbackImage(target);
        for (int i = 1; i < warmup; ++i) renderFrame(gpu.renderer, gpuScene, scene, target, first);
        std::vector<double> gpuMs, cpuMs;
        const FrameOptions timed{.shading = m, .readback = false};
        for (int i = 0; i < frames; ++i) {
          const FrameTiming t = renderFrame(gpu.renderer, gpuScene, scene, target, timed);
          gpuMs.push_back(t.gpuMs);
          cpuMs.push_back(t.cpuMs);
          if (t.statistics) row.statistics = *t.statistics;
        }
        row.gpuMedianMs = percentile(gpuMs, 0.5);
        row.gpuP10Ms = percentile(gpuMs, 0.1);
        row.gpuP90Ms = percentile(gpuMs, 0.9);
        row.cpuMedianMs = percentile(cpuMs, 0.5);
        Result<ImageMetrics> metrics = compareImages(image, ref.image, CompareMask::BothCovered);
        if (metrics) {
          row.shading = *metrics;
          row.silhouette = metrics->coverageMismatch;
        }
        row.referenceSeconds = ref.seconds;
        // The images of the base configuration, for the side-by-side figure.
        if (cfg.sweep == "tessellation" && cfg.t.segments == sw.baseTessellation.segments) {
          const fs::path dir = o.outDir / "images";
          (void)writeImage(dir / fmt::format("{}_{}.png", name, toString(m)), image);
          (void)writeImage(dir / fmt::format("{}_{}_error.png", name, toString(m)),
                           errorHeatmap(image, ref.image, 0.1));
          (void)writeImage(dir / fmt::format("{}_reference.png", name), ref.image);
        }
        log::info(
            "bench: {} {} {} {}x{} {}x{} lights {}: gpu {:.2f} ms, rmse {:.5f}, silhouette {}",
            name, cfg.sweep, toString(m), cfg.w, cfg.h, cfg.t.segments, cfg.t.rings, cfg.lights,
            row.gpuMedianMs, row.shading.rmse, row.silhouette);
        if (progress)
          std::fprintf(stderr, "\rbench: %zu of %zu configurations", report.rows.size() + 1, total);
        report.rows.push_back(row);
      }
      destroyOffscreenTarget(gpu.context, target);
      destroyGpuScene(gpu.renderer, gpuScene);
    }
  }
  if (progress && total > 0) std::fprintf(stderr, "\n");
  if (o.effects) {
    Result<EffectsReport> effects =
        runEffects(gpu, o, warmup, o.quick ? std::min(o.frames, 3) : o.frames);
    if (!effects) return effects.error();
    report.effects = std::move(*effects);
  }
  for (const PipelineCreation &pc : gpu.renderer.creations)
    report.pipelineCreations.push_back({pc.name, pc.milliseconds});
  if (gpu.context.validation->total() > 0)
    return Error{fmt::format("{} Vulkan validation messages during the benchmark",
                             gpu.context.validation->total())};
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (Result<void> w = writeOutputs(report, o.outDir); !w) return w.error();
  const bool plots = !report.rows.empty() && runPlots(o.outDir);
  writeReport(report, o.outDir, plots);
  return report;
}

} // namespace sl
