#include "bench/bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <tuple>

#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/log.h"
#include "gpu/shaders.h"
#include "image/image_io.h"
#include "reference/exact_reference.h"
#include "render/render_frame.h"
#include "scene/scene_loader.h"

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
  {
    std::ofstream out(dir / "results.json");
    out << j.dump(2) << "\n";
    if (!out) return Error{fmt::format("{}: cannot write", (dir / "results.json").string())};
  }
  std::ofstream csv(dir / "results.csv");
  csv << "# device: " << report.device << "\n# driver: " << report.driver
      << "\n# build: " << report.build << "\n";
  const nlohmann::json first =
      report.rows.empty() ? nlohmann::json::object() : toJson(report.rows.front());
  bool head = true;
  for (auto it = first.begin(); it != first.end(); ++it)
    csv << (head ? "" : ",") << it.key(), head = false;
  csv << "\n";
  for (const BenchRow &r : report.rows) {
    const nlohmann::json row = toJson(r);
    head = true;
    for (auto it = row.begin(); it != row.end(); ++it) {
      csv << (head ? "" : ",")
          << (it->is_string() ? csvEscape(it->get<std::string>()) : it->dump());
      head = false;
    }
    csv << "\n";
  }
  if (!csv) return Error{fmt::format("{}: cannot write", (dir / "results.csv").string())};
  return {};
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
  if (progress) std::fprintf(stderr, "\n");
  for (const PipelineCreation &pc : gpu.renderer.creations)
    report.pipelineCreations.push_back({pc.name, pc.milliseconds});
  if (gpu.context.validation->total() > 0)
    return Error{fmt::format("{} Vulkan validation messages during the benchmark",
                             gpu.context.validation->total())};
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (Result<void> w = writeOutputs(report, o.outDir); !w) return w.error();
  const bool plots = runPlots(o.outDir);
  writeReport(report, o.outDir, plots);
  return report;
}

} // namespace sl
